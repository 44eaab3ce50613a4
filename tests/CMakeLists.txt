find_package(Catch2 2 REQUIRED)
include(Catch)

# No router discovery and no STUN in any test (see no_discovery.cmake): set once, for every
# test ctest runs from the top build folder or from tests/.
set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/no_discovery.cmake)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/no_discovery.cmake)

add_library(kumite_test_support STATIC test_main.cpp support.cpp)
target_link_libraries(kumite_test_support PUBLIC Catch2::Catch2 kumite_sim)

add_executable(sim_tests
  sim/determinism_test.cpp
  sim/joint_space_test.cpp
  sim/match_state_test.cpp
  sim/arm_hit_test.cpp
  sim/crouch_test.cpp
  sim/model_test.cpp
  sim/scoring_test.cpp
  sim/track_test.cpp
  sim/world_test.cpp)
target_link_libraries(sim_tests PRIVATE kumite_test_support kumite_sim)
target_include_directories(sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)  # detail headers of the joint space
catch_discover_tests(sim_tests TEST_PREFIX "sim: ")

add_executable(control_tests
  control/ai_test.cpp
  control/ai_duck_test.cpp
  control/aim_test.cpp
  control/cmaes_test.cpp
  control/costs_test.cpp
  control/task_test.cpp
  control/plan_test.cpp
  control/planner_test.cpp
  control/thread_pool_test.cpp)
target_link_libraries(control_tests PRIVATE kumite_test_support kumite_game)
catch_discover_tests(control_tests TEST_PREFIX "control: " PROPERTIES TIMEOUT 900)

add_test(NAME "app: kumite command line" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_test.sh $<TARGET_FILE:kumite> ${PROJECT_SOURCE_DIR}/data)
# Installing and packaging (tools/packaging): into a temporary prefix, and the .deb.
add_test(NAME "app: cmake --install into a prefix, run from elsewhere"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME "app: the .deb package" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/deb_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties("app: the .deb package" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

add_subdirectory(net)
add_subdirectory(nat)
add_subdirectory(game)
add_subdirectory(desync)
add_subdirectory(stream)
add_subdirectory(replay)
add_subdirectory(redis)
add_subdirectory(asan)
add_test(NAME "netcond: command line" COMMAND bash ${PROJECT_SOURCE_DIR}/tools/netcond/cli_test.sh $<TARGET_FILE:kumite-netcond>)
add_test(NAME "bench: kumite-bench command line" COMMAND bash ${PROJECT_SOURCE_DIR}/tools/bench/cli_test.sh $<TARGET_FILE:kumite-bench> $<TARGET_FILE:kumite>)
# The decoders' libFuzzer targets need clang: the script builds them in their own folder
# with clang++-14 and runs a fixed number of inputs of each over its seed corpus (the wire
# format, the match stream entries, the snapshot state bytes, match records, the data files'
# parser). The long campaign is tools/fuzz/run_fuzz.sh's (README, "Fuzzing the decoders").
add_test(NAME "fuzz: every decoder, 20000 inputs each"
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/fuzz/run_fuzz.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fuzz-build 20000)
set_tests_properties("fuzz: every decoder, 20000 inputs each" PROPERTIES TIMEOUT 900)
if(KUMITE_BUILD_CLIENT)
  add_subdirectory(client)
endif()
