add_subdirectory(bench)
add_subdirectory(netcond)
add_subdirectory(fuzz)
add_subdirectory(desync)
