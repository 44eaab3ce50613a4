# Tests of the match stream: its codec, the builder and the follower (stream_tests), and
# the Redis publisher and reader against real redis-server processes (see redis_fixture.h).
add_executable(stream_tests
  match_stream_test.cpp
  recorded_match.cpp
  stream_follower_test.cpp)
target_link_libraries(stream_tests PRIVATE kumite_test_support kumite_stream)
catch_discover_tests(stream_tests TEST_PREFIX "stream: " PROPERTIES TIMEOUT 300)
