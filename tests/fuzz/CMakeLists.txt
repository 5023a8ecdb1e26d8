# libFuzzer targets (issue 11, deliverable 2): one executable per fuzz_<name>.cpp, each with a seed
# corpus in corpus/<name>/, built into <build>/tests/fuzz/. Clang only; built when the top-level
# SHADESCAN_FUZZ option is on, in a build directory of its own (scripts/fuzz configures one with
# SHADESCAN_SANITIZE=address,undefined, which the project applies to every target).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SHADESCAN_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()

# Coverage for libFuzzer inside the project's own libraries, not only in the target sources.
foreach(lib shadescan_base shadescan_images shadescan_models shadescan_pipeline shadescan_capture
            shadescan_camera shadescan_config shadescan_render)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

set(SHADESCAN_FUZZ_DIR ${CMAKE_CURRENT_LIST_DIR})
set(SHADESCAN_FUZZ_TARGETS "")
function(shadescan_fuzz_target name)
  set(target fuzz_${name})
  add_executable(${target} ${SHADESCAN_FUZZ_DIR}/fuzz_${name}.cpp)
  target_include_directories(${target} PRIVATE ${SHADESCAN_FUZZ_DIR})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/fuzz)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE ${ARGN} shadescan_warnings)
  set(SHADESCAN_FUZZ_TARGETS ${SHADESCAN_FUZZ_TARGETS} ${target} PARENT_SCOPE)
  # CTest: the seed corpus runs clean (-runs=0: the corpus only, no fuzzing), and every crash
  # found before (crashes/<name>/, one reproducer a file) now passes.
  add_test(NAME fuzz_${name}_corpus
           COMMAND ${target} -runs=0 -timeout=10 -rss_limit_mb=2048 ${SHADESCAN_FUZZ_DIR}/corpus/${name})
  file(GLOB crashes CONFIGURE_DEPENDS ${SHADESCAN_FUZZ_DIR}/crashes/${name}/*)
  list(FILTER crashes EXCLUDE REGEX "[.](md|txt)$")
  # One test a reproducer: libFuzzer stops at the first input that fails.
  foreach(crash ${crashes})
    get_filename_component(crash_name ${crash} NAME)
    add_test(NAME fuzz_${name}_crash_${crash_name}
             COMMAND ${target} -timeout=10 -rss_limit_mb=2048 ${crash})
  endforeach()
endfunction()

shadescan_fuzz_target(image_decode shadescan_images shadescan_base)
shadescan_fuzz_target(mask shadescan_images shadescan_base)
shadescan_fuzz_target(frame_mjpeg shadescan_camera shadescan_images shadescan_base)
shadescan_fuzz_target(frame_raw shadescan_camera shadescan_base)
shadescan_fuzz_target(config shadescan_config shadescan_base)
shadescan_fuzz_target(model_read shadescan_render shadescan_models shadescan_base)
shadescan_fuzz_target(reconstruct shadescan_pipeline shadescan_images shadescan_base)

# `cmake --build BUILD --target fuzz` builds every target; scripts/fuzz runs them.
add_custom_target(fuzz DEPENDS ${SHADESCAN_FUZZ_TARGETS})

# The generator of the seed corpora (make_seeds.cpp); not part of `fuzz`, run by hand.
add_executable(make_fuzz_seeds EXCLUDE_FROM_ALL ${SHADESCAN_FUZZ_DIR}/make_seeds.cpp)
set_target_properties(make_fuzz_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/fuzz)
target_link_libraries(make_fuzz_seeds PRIVATE shadescan_models shadescan_pipeline opencv_imgcodecs
                      opencv_imgproc)
