# Tests of the ways a host behind a home router becomes reachable (issue 15). nat_tests are
# unit tests on loopback only (match codes, STUN and probe state machines, raw datagrams on
# the ENet socket, NAT-PMP against a gateway the test plays on 127.0.0.1); nat_test.sh runs
# real kumite processes through real NATs in network namespaces it builds and removes.
add_executable(nat_tests
  match_code_test.cpp
  port_mapping_test.cpp
  rendezvous_test.cpp
  stun_test.cpp
  transport_datagram_test.cpp)
target_link_libraries(nat_tests PRIVATE kumite_test_support kumite_net Threads::Threads)
catch_discover_tests(nat_tests TEST_PREFIX "nat: " PROPERTIES TIMEOUT 60)
