add_library(kumite_game STATIC local_session.cpp)
target_link_libraries(kumite_game PUBLIC kumite_control)

# The peer backend (issue 5): lockstep over ENet. Its internal headers are included as
# "game/..." (kumite_internal, private: targets that include them link it too); it needs the net library (wire format,
# transport) on top of the game layer.
add_library(kumite_peer STATIC
  hash_checks.cpp
  lockstep.cpp
  match_record.cpp
  peer_link.cpp
  peer_planner.cpp
  peer_session.cpp
  peer_sync.cpp)
target_link_libraries(kumite_peer PUBLIC kumite_game kumite_net PRIVATE kumite_internal)
