# kumite_version: the version and git commit every program prints with --version
# (include/kumite/version.h). The source is generated into the build folder at configure
# time and re-stamped at every build, so the commit is never stale.
set(KUMITE_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
set(KUMITE_STAMP_ARGS
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in
  -DOUTPUT=${KUMITE_VERSION_CPP} -DKUMITE_VERSION=${PROJECT_VERSION})
execute_process(COMMAND ${CMAKE_COMMAND} ${KUMITE_STAMP_ARGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/stamp_version.cmake)
add_custom_target(kumite_version_stamp
  COMMAND ${CMAKE_COMMAND} ${KUMITE_STAMP_ARGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/stamp_version.cmake
  BYPRODUCTS ${KUMITE_VERSION_CPP}
  VERBATIM)

add_library(kumite_version STATIC ${KUMITE_VERSION_CPP})
add_dependencies(kumite_version kumite_version_stamp)
target_link_libraries(kumite_version PUBLIC kumite_options)
