# The manual pages of man/: lexgrog reads their NAME lines, man renders them without a groff
# warning, and every command, option and configuration key of the built programs is in them
# (check_pages.sh says what exactly). Runs the built shadescan and shadescand.
add_test(NAME man_pages
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_pages.sh $<TARGET_FILE:shadescan>
          $<TARGET_FILE:shadescand> ${PROJECT_SOURCE_DIR}/config/config.cpp ${PROJECT_VERSION}
          ${SHADESCAN_MAN_PAGES})
set_tests_properties(man_pages PROPERTIES LABELS man TIMEOUT 120)
