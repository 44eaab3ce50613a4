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
target_link_libraries(nat_tests PRIVATE kumite_test_support kumite_net kumite_internal Threads::Threads)
# NAT-PMP has one fixed port (5351): the port-mapping cases play or probe a gateway on
# 127.0.0.1:5351, so two of them at once (ctest -j) would answer each other's requests.
catch_discover_tests(nat_tests TEST_PREFIX "nat: " PROPERTIES TIMEOUT 60 RESOURCE_LOCK natpmp_loopback_5351)

# One ctest test per case, so they run in parallel; each builds namespaces named after its
# own process id. Exit 77: namespaces cannot be built here (skipped, never passed).
foreach(case offline upnp natpmp punch-restricted punch-full punch-netem punch-loss symmetric lan)
  add_test(NAME "nat: ${case} (network namespaces)"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nat_test.sh ${case} $<TARGET_FILE:kumite> ${PROJECT_SOURCE_DIR}/data)
  set_tests_properties("nat: ${case} (network namespaces)" PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77)
endforeach()
