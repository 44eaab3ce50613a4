# Tests of net/ and tools/netcond. Each binds port 0 (no collisions when ctest runs them in
# parallel) and stops by itself within a few seconds. For tests/CMakeLists.txt (after
# include(Catch) and kumite_test_support):  add_subdirectory(net)
add_executable(net_tests
  channel_test.cpp
  lockstep_test.cpp
  spectator_channel_test.cpp
  wire_test.cpp
  transport_test.cpp
  netcond_test.cpp)
target_link_libraries(net_tests PRIVATE kumite_test_support kumite_net kumite_netcond kumite_internal Threads::Threads)
catch_discover_tests(net_tests TEST_PREFIX "net: ")
