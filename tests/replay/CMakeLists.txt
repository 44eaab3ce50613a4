# Replays (issue 11): the record file, re-simulation, seeking and the instant replay in one
# process (replay_tests); the real program writing and re-simulating records, a networked
# pair over 127.0.0.1 included (replay_cli_test.sh, one ctest test per case); and the replay
# window and the instant replay under Xvfb (replay_window_test.sh).
add_executable(replay_tests replay_test.cpp)
target_link_libraries(replay_tests PRIVATE kumite_test_support kumite_replay kumite_internal)
catch_discover_tests(replay_tests TEST_PREFIX "replay: " PROPERTIES TIMEOUT 300)

foreach(case network local refused)
  add_test(NAME "replay: command line, ${case}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_cli_test.sh ${case} $<TARGET_FILE:kumite> ${PROJECT_SOURCE_DIR}/data)
  set_tests_properties("replay: command line, ${case}" PROPERTIES TIMEOUT 400)
endforeach()

if(KUMITE_BUILD_CLIENT)
  add_test(NAME "replay: window, seeking and the instant replay under Xvfb"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_window_test.sh $<TARGET_FILE:kumite> $<TARGET_FILE:png_probe>
                   ${PROJECT_SOURCE_DIR}/data)
  # 77: Xvfb is not installed (the test cannot run here, which is not a failure).
  set_tests_properties("replay: window, seeking and the instant replay under Xvfb" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  if(KUMITE_SANITIZE)
    set_property(TEST "replay: window, seeking and the instant replay under Xvfb" APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
endif()
