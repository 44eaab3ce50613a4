# kumite-desync: the desync testing harness (issue 12). One file per subcommand; the shared
# pieces (options, JSON, the fault script, the peers' processes) in files of their own.
add_executable(kumite-desync
  main.cpp
  common.cpp
  synctest.cpp
  dump.cpp
  diff.cpp
  verify.cpp
  faults.cpp
  process.cpp
  match.cpp
  match_checks.cpp
  timeline_svg.cpp)
target_include_directories(kumite-desync PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
target_link_libraries(kumite-desync PRIVATE kumite_cli kumite_peer nlohmann_json::nlohmann_json)

# A test library (never installed): another C library's math, one ulp off glibc's, for the
# cross-build preset run with only the math library differing (libm_nudge.cpp).
add_library(kumite-libm-nudge SHARED libm_nudge.cpp)
target_link_libraries(kumite-libm-nudge PRIVATE kumite_options ${CMAKE_DL_LIBS})
set_target_properties(kumite-libm-nudge PROPERTIES PREFIX "")
