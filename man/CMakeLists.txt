# The manual pages, written in roff (man macros) and installed as they are:
# shadescan(1), shadescand(8), shadescan.toml(5). tests/man checks them (lexgrog, man --warnings,
# and that every command, option and configuration key is in them).
include(GNUInstallDirs)
set(SHADESCAN_MAN_PAGES
  ${CMAKE_CURRENT_SOURCE_DIR}/shadescan.1
  ${CMAKE_CURRENT_SOURCE_DIR}/shadescand.8
  ${CMAKE_CURRENT_SOURCE_DIR}/shadescan.toml.5
  PARENT_SCOPE)
install(FILES shadescan.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES shadescan.toml.5 DESTINATION ${CMAKE_INSTALL_MANDIR}/man5)
install(FILES shadescand.8 DESTINATION ${CMAKE_INSTALL_MANDIR}/man8)
