# kumite-netcond: a seeded UDP network conditioner. The proxy is a library so the tests can
# run it in-process; main.cpp is the command line.
add_library(kumite_netcond STATIC conditioner.cpp)
target_link_libraries(kumite_netcond PUBLIC kumite_options kumite_rng PRIVATE kumite_internal)

add_executable(kumite-netcond main.cpp)
target_link_libraries(kumite-netcond PRIVATE kumite_netcond kumite_net kumite_cli kumite_version kumite_internal nlohmann_json::nlohmann_json)

# Command-line smoke test, for the lead to register:
#   add_test(NAME "netcond: command line" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:kumite-netcond>)
