# shadescand: the daemon. Everything but main() is in the library, so tests link the same code.
shadescan_library(shadescan_daemon
  HEADERS args.hpp frame_id.hpp frame_result.hpp log.hpp loop.hpp make_source.hpp metrics.hpp
          notify.hpp record.hpp signals.hpp spool.hpp status.hpp worker_pool.hpp
  SOURCES args.cpp frame_id.cpp frame_result.cpp log.cpp loop.cpp make_source.cpp metrics.cpp
          notify.cpp record.cpp signals.cpp spool.cpp status.cpp worker_pool.cpp
  PUBLIC shadescan_config shadescan_capture shadescan_models shadescan_pipeline shadescan_base
         nlohmann_json::nlohmann_json
  PRIVATE shadescan_render shadescan_images CLI11::CLI11 PkgConfig::SYSTEMD)
# OFF builds the daemon without live cameras (kind = "v4l2"/"libcamera" is then a config error).
option(SHADESCAN_DAEMON_CAMERA "link capture/camera into shadescand when it exists" ON)
if(TARGET shadescan_camera AND SHADESCAN_DAEMON_CAMERA)
  target_link_libraries(shadescan_daemon PRIVATE shadescan_camera)
  target_compile_definitions(shadescan_daemon PRIVATE SHADESCAN_HAVE_CAMERA)
endif()

# The daemon is a module loaded by a small launcher, which blocks SIGTERM before the daemon's
# libraries load (launcher.cpp says why).
include(GNUInstallDirs)
add_library(shadescand_module MODULE daemon_main.cpp)
set_target_properties(shadescand_module PROPERTIES OUTPUT_NAME shadescand PREFIX ""
  CXX_VISIBILITY_PRESET hidden)
target_link_libraries(shadescand_module PRIVATE shadescan_daemon shadescan_warnings)
add_executable(shadescand launcher.cpp)
target_link_libraries(shadescand PRIVATE shadescan_base shadescan_warnings)
target_compile_definitions(shadescand PRIVATE
  SHADESCAN_BUILD_DIR="${PROJECT_BINARY_DIR}"
  SHADESCAN_MODULE_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(shadescand shadescand_module)
# The unit's ExecStart is /usr/sbin/shadescand: install with -DCMAKE_INSTALL_PREFIX=/usr, for
# which GNUInstallDirs puts the configuration in /etc/shadescan (else <prefix>/etc/shadescan).
install(TARGETS shadescand RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
install(TARGETS shadescand_module LIBRARY DESTINATION lib/shadescan)  # base/module.hpp
install(FILES ${PROJECT_SOURCE_DIR}/config/shadescan.toml
  DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/shadescan)
# Relative to the prefix, or absolute: Debian 12 packages keep units in /lib/systemd/system, the
# only folder its debhelper (13.11) enables and starts units from (debian/rules sets it).
set(SHADESCAN_SYSTEMD_UNIT_DIR lib/systemd/system CACHE STRING
  "where the systemd unit is installed (relative to the prefix, or absolute)")
install(FILES ${PROJECT_SOURCE_DIR}/systemd/shadescand.service
  DESTINATION ${SHADESCAN_SYSTEMD_UNIT_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/systemd/shadescan.sysusers.conf DESTINATION lib/sysusers.d
  RENAME shadescan.conf)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/shadescan.tmpfiles.conf DESTINATION lib/tmpfiles.d
  RENAME shadescan.conf)
