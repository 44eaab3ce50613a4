# Read by ctest before it runs any test (TEST_INCLUDE_FILES of the top directory and of
# tests/): every test process inherits KUMITE_NO_DISCOVERY=1, so no `kumite host` a test
# starts asks a router for a port mapping or a STUN server for its address: both would send
# packets off the machine. The NAT tests turn it off only inside network namespaces of
# their own (tests/nat/nat_test.sh), and check that a host started this way sends nothing
# off loopback.
set(ENV{KUMITE_NO_DISCOVERY} 1)
