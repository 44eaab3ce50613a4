# The sanitizer step of every test run, CI's included (issue 14): the unit-test programs built
# again from the asan preset (ASan + UBSan, CMakePresets.json) in <build>/asan and run whole,
# with the leak check on. "asan: build" configures and builds that tree, niced, while the other
# tests run: the real-time network tests among them leave most of the CPU idle. The asan:
# tests of the programs need it (a fixture); if it fails they do not run, and ctest fails.
# The canary commits each kind of error once and expects the sanitizer's report: the proof
# that the programs beside it really run under the sanitizers.
set(asan_options "ASAN_OPTIONS=halt_on_error=1:detect_leaks=1" "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
set(asan_canary_reports
  heap "AddressSanitizer: heap-use-after-free"
  leak "LeakSanitizer: detected memory leaks"
  ub "runtime error: signed integer overflow")

function(kumite_asan_canary_tests canary)
  set(reports ${asan_canary_reports})
  while(reports)
    list(POP_FRONT reports kind report)
    add_test(NAME "asan: the canary's ${kind} error is reported" COMMAND ${canary} ${kind})
    set_tests_properties("asan: the canary's ${kind} error is reported" PROPERTIES
                         PASS_REGULAR_EXPRESSION "${report}" ENVIRONMENT "${asan_options}" LABELS asan ${ARGN})
  endwhile()
endfunction()

if(KUMITE_SANITIZE)
  # In the sanitizer tree itself: the canary, and its tests for `ctest --preset asan`.
  add_executable(kumite-asan-canary canary.cpp)
  target_link_libraries(kumite-asan-canary PRIVATE kumite_options)
  kumite_asan_canary_tests($<TARGET_FILE:kumite-asan-canary>)
  return()
endif()

option(KUMITE_ASAN_TESTS "Build the unit tests with ASan + UBSan in <build>/asan and run them with the other tests" ON)
if(NOT KUMITE_ASAN_TESTS)
  return()
endif()
set(asan_programs sim_tests control_tests net_tests stream_tests game_tests replay_tests desync_tests)
set(asan_dir ${CMAKE_BINARY_DIR}/asan)
add_test(NAME "asan: build the unit tests with ASan and UBSan"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/asan_build.sh ${PROJECT_SOURCE_DIR} ${asan_dir} "${CMAKE_CXX_COMPILER_LAUNCHER}"
                 ${asan_programs} kumite-asan-canary)
# COST: started first, since everything asan: waits for it.
set_tests_properties("asan: build the unit tests with ASan and UBSan" PROPERTIES
                     FIXTURES_SETUP asan_build TIMEOUT 1800 COST 100000 LABELS asan)
foreach(program ${asan_programs})
  add_test(NAME "asan: ${program}" COMMAND ${asan_dir}/bin/${program})
  set_tests_properties("asan: ${program}" PROPERTIES
                       FIXTURES_REQUIRED asan_build ENVIRONMENT "${asan_options}" LABELS asan TIMEOUT 900)
endforeach()
kumite_asan_canary_tests(${asan_dir}/bin/kumite-asan-canary FIXTURES_REQUIRED asan_build)
