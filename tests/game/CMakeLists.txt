# Tests of network play (issue 5): the pure lockstep bookkeeping, the match record, the
# planning thread's prediction and two peer sessions in one process (game_tests); and real
# `kumite host` / `kumite join` processes over 127.0.0.1 (peer_test.sh), one ctest test per
# case so they run in parallel. Every host listens on port 0 and the scripts read the port it
# got, so parallel runs never collide; every process runs under `timeout`.
add_executable(game_tests
  hash_checks_test.cpp
  hud_tasks_test.cpp
  match_record_test.cpp
  peer_link_test.cpp
  peer_session_test.cpp)
target_link_libraries(game_tests PRIVATE kumite_test_support kumite_peer kumite_internal)
catch_discover_tests(game_tests TEST_PREFIX "game: " PROPERTIES TIMEOUT 120)

add_executable(kumite-test-intruder net_intruder.cpp)
target_link_libraries(kumite-test-intruder PRIVATE kumite_peer kumite_internal)

foreach(case play600 perturb netcond mismatch intruders kill)
  add_test(NAME "peer: ${case}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/peer_test.sh ${case} $<TARGET_FILE:kumite> $<TARGET_FILE:kumite-netcond>
                   $<TARGET_FILE:kumite-test-intruder> ${PROJECT_SOURCE_DIR}/data)
  set_tests_properties("peer: ${case}" PROPERTIES TIMEOUT 240)
endforeach()

# Spectators (issue 10): headless `kumite spectate` processes following real matches.
foreach(case follow many frozen)
  add_test(NAME "spectate: ${case}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/spectate_test.sh ${case} $<TARGET_FILE:kumite> ${PROJECT_SOURCE_DIR}/data)
  set_tests_properties("spectate: ${case}" PROPERTIES TIMEOUT 300)
endforeach()
if(KUMITE_BUILD_CLIENT)
  add_test(NAME "spectate: networked windows under Xvfb"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/spectate_test.sh window $<TARGET_FILE:kumite> ${PROJECT_SOURCE_DIR}/data
                   $<TARGET_FILE:png_probe>)
  set_tests_properties("spectate: networked windows under Xvfb" PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
