# Tests of the match stream: its codec, the builder and the follower (stream_tests), and
# the Redis publisher and reader against real redis-server processes (see redis_fixture.h).
# Recorded matches as streams, shared with the Redis tests.
add_library(kumite_recorded_match STATIC recorded_match.cpp)
target_link_libraries(kumite_recorded_match PUBLIC kumite_test_support kumite_stream PRIVATE kumite_internal)

add_executable(stream_tests
  match_stream_test.cpp
  stream_follower_test.cpp)
target_link_libraries(stream_tests PRIVATE kumite_test_support kumite_stream kumite_recorded_match kumite_internal)
catch_discover_tests(stream_tests TEST_PREFIX "stream: " PROPERTIES TIMEOUT 300)
