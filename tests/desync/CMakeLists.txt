# Tests of the desync harness (issue 12): the state's field table and its tools (desync_tests),
# and kumite-desync itself run as a program (desync_test.sh, one ctest test per case).
add_executable(desync_tests state_tools_test.cpp corpus_test.cpp)
target_link_libraries(desync_tests PRIVATE kumite_test_support kumite_peer)
target_include_directories(desync_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)  # game/match_record.h
catch_discover_tests(desync_tests TEST_PREFIX "desync: ")

foreach(case cli synctest ai-synctest inject dump-diff no-snapshots verify
        preset-clean preset-lossy preset-mobile preset-freeze preset-blackout preset-perturb-every-10s preset-kill-joiner preset-cross-build)
  add_test(NAME "desync: kumite-desync ${case}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/desync_test.sh ${case} $<TARGET_FILE:kumite-desync> ${PROJECT_SOURCE_DIR}/data
                   $<TARGET_FILE:kumite-libm-nudge>)
  set_tests_properties("desync: kumite-desync ${case}" PROPERTIES TIMEOUT 300)
endforeach()
