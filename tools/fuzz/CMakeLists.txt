# libFuzzer targets, one per decoder of untrusted bytes: the wire format, the match stream
# entries (spectators, Redis), the snapshot state bytes, match record files and the data files'
# parser. -fsanitize=fuzzer is clang's, so they are built only with KUMITE_FUZZ=ON and clang
# (e.g. CXX=clang++-14). The decoders' sources are compiled once, with the fuzzer's coverage
# instrumentation, into an object library every target shares (run_fuzz.sh builds and runs
# them).
if(NOT KUMITE_FUZZ OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  return()
endif()

set(KUMITE_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
set(KUMITE_FUZZ_SRC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
add_library(kumite_fuzz_decoders OBJECT
  ${KUMITE_FUZZ_SRC}/net/wire.cpp
  ${KUMITE_FUZZ_SRC}/src/sim/action.cpp
  ${KUMITE_FUZZ_SRC}/src/sim/action_bytes.cpp
  ${KUMITE_FUZZ_SRC}/src/sim/bytes.cpp
  ${KUMITE_FUZZ_SRC}/src/sim/kv_file.cpp
  ${KUMITE_FUZZ_SRC}/src/sim/match_state.cpp
  ${KUMITE_FUZZ_SRC}/src/sim/model.cpp
  ${KUMITE_FUZZ_SRC}/src/sim/state_fields.cpp
  ${KUMITE_FUZZ_SRC}/src/sim/state_validation.cpp
  ${KUMITE_FUZZ_SRC}/src/game/hud_tasks.cpp
  ${KUMITE_FUZZ_SRC}/src/game/match_record.cpp
  ${KUMITE_FUZZ_SRC}/src/game/match_stream.cpp
  ${KUMITE_FUZZ_SRC}/src/game/record_file.cpp
  ${KUMITE_FUZZ_SRC}/src/game/stream_builder.cpp)
target_include_directories(kumite_fuzz_decoders PUBLIC ${KUMITE_FUZZ_SRC} ${KUMITE_FUZZ_SRC}/src ${KUMITE_FUZZ_SRC}/src/sim)
target_link_libraries(kumite_fuzz_decoders PUBLIC kumite_options Eigen3::Eigen)
target_compile_options(kumite_fuzz_decoders PRIVATE ${KUMITE_FUZZ_FLAGS})

# libFuzzer writes new inputs into its first corpus folder: run_fuzz.sh gives it a scratch one
# (<target>-corpus-work here) first, so the committed seed corpus stays as generated.
foreach(target wire stream state record kv)
  add_executable(kumite-${target}-fuzz ${target}_fuzz.cpp)
  target_link_libraries(kumite-${target}-fuzz PRIVATE kumite_fuzz_decoders kumite_version)
  target_compile_options(kumite-${target}-fuzz PRIVATE ${KUMITE_FUZZ_FLAGS})
  target_link_options(kumite-${target}-fuzz PRIVATE ${KUMITE_FUZZ_FLAGS})
endforeach()
