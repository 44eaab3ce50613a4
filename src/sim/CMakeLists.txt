add_library(kumite_sim STATIC
  action.cpp
  action_bytes.cpp
  actuators.cpp
  arm_hits.cpp
  crouch.cpp
  joint_space.cpp
  bytes.cpp
  data_dir.cpp
  geometry.cpp
  kv_file.cpp
  match_state.cpp
  model.cpp
  scenario.cpp
  scoring.cpp
  state_diff.cpp
  state_fields.cpp
  state_text.cpp
  state_validation.cpp
  world.cpp)
target_link_libraries(kumite_sim PUBLIC kumite_options Eigen3::Eigen PRIVATE PkgConfig::BULLET)
target_include_directories(kumite_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# An installed program finds its data from its own folder: the path from the programs'
# folder to the data folder, relative so that the installed tree can move.
file(RELATIVE_PATH KUMITE_DATA_FROM_BINDIR /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${CMAKE_INSTALL_DATADIR}/kumite/data)
set_property(SOURCE data_dir.cpp APPEND PROPERTY COMPILE_DEFINITIONS KUMITE_DATA_FROM_BINDIR="${KUMITE_DATA_FROM_BINDIR}")
