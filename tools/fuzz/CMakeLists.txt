# libFuzzer targets. -fsanitize=fuzzer is clang's, so they are built only with
# KUMITE_FUZZ=ON and clang (e.g. CXX=clang++-14). The decoder's sources are compiled into the
# target itself so that they carry the fuzzer's coverage instrumentation.
if(NOT KUMITE_FUZZ OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  return()
endif()

set(KUMITE_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

add_executable(kumite-wire-fuzz
  wire_fuzz.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../../net/wire.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../../src/sim/bytes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../../src/sim/action_bytes.cpp)
target_include_directories(kumite-wire-fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(kumite-wire-fuzz PRIVATE kumite_options Eigen3::Eigen)
target_compile_options(kumite-wire-fuzz PRIVATE ${KUMITE_FUZZ_FLAGS})
target_link_options(kumite-wire-fuzz PRIVATE ${KUMITE_FUZZ_FLAGS})

# libFuzzer writes new inputs into its first corpus folder: give it a scratch one first, so
# the committed seed corpus stays as generated. For the lead to register:
#   add_test(NAME "fuzz: wire format" COMMAND kumite-wire-fuzz -runs=20000
#            ${CMAKE_CURRENT_BINARY_DIR}/corpus-work ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus-work)

# The match stream codec (src/game/match_stream.h); textProblem comes from the wire format.
add_executable(kumite-stream-fuzz
  stream_fuzz.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../../src/game/match_stream.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../../net/wire.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../../src/sim/bytes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../../src/sim/action_bytes.cpp)
target_include_directories(kumite-stream-fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../.. ${CMAKE_CURRENT_SOURCE_DIR}/../../src)
target_link_libraries(kumite-stream-fuzz PRIVATE kumite_options Eigen3::Eigen)
target_compile_options(kumite-stream-fuzz PRIVATE ${KUMITE_FUZZ_FLAGS})
target_link_options(kumite-stream-fuzz PRIVATE ${KUMITE_FUZZ_FLAGS})
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/stream-corpus-work)
