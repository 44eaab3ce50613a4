# Tests of the Redis fan-out against real redis-server processes on free 127.0.0.1 ports
# (redis_fixture.h starts and always stops them). kumite_redis_fixture is there for other
# tests to reuse; tests/redis_fixture.sh does the same for bash tests.
add_library(kumite_redis_fixture STATIC redis_fixture.cpp)
target_include_directories(kumite_redis_fixture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kumite_redis_fixture PUBLIC kumite_options)

add_executable(redis_tests
  redis_stream_test.cpp
  redis_url_test.cpp)
target_link_libraries(redis_tests PRIVATE kumite_test_support kumite_redis kumite_redis_fixture kumite_recorded_match kumite_internal)
catch_discover_tests(redis_tests TEST_PREFIX "redis: " PROPERTIES TIMEOUT 120)

# `kumite --headless --publish`, `kumite host --publish`, `kumite spectate redis://` (headless,
# re-publishing, recording) and `kumite replay redis://` as real processes.
foreach(case replica kill host host-kill usage)
  add_test(NAME "redis: spectate ${case}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/spectate_test.sh ${case} $<TARGET_FILE:kumite> ${PROJECT_SOURCE_DIR}/data)
  set_tests_properties("redis: spectate ${case}" PROPERTIES TIMEOUT 300)
endforeach()
if(KUMITE_BUILD_CLIENT)
  add_test(NAME "redis: spectate window under Xvfb"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/spectate_test.sh window $<TARGET_FILE:kumite> ${PROJECT_SOURCE_DIR}/data
                   $<TARGET_FILE:png_probe>)
  set_tests_properties("redis: spectate window under Xvfb" PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
