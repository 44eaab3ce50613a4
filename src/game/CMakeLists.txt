add_library(kumite_game STATIC local_session.cpp)
target_link_libraries(kumite_game PUBLIC kumite_control)

# The peer backend (issue 5): lockstep over ENet. Its internal headers are included as
# "game/...", so the src/ folder is an include root; it needs the net library (wire format,
# transport) on top of the game layer.
add_library(kumite_peer STATIC
  hash_checks.cpp
  hud_tasks.cpp
  match_record.cpp
  peer_link.cpp
  peer_match.cpp
  peer_planner.cpp
  peer_session.cpp
  peer_sync.cpp)
target_include_directories(kumite_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(kumite_peer PUBLIC kumite_game kumite_net)

# The match stream (spectators, Redis fan-out, match records, replays): its codec, the
# follower that turns entries back into states, and the builder that cuts a match into
# entries. textProblem (printable UTF-8) comes from the wire format.
add_library(kumite_stream STATIC
  match_stream.cpp
  stream_builder.cpp
  stream_follower.cpp)
target_include_directories(kumite_stream PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(kumite_stream PUBLIC kumite_game kumite_net)

# The Redis fan-out of the match stream (issue 10 part 4): redis:// addresses, a publisher
# and a reader, each on its own thread, over Debian's hiredis.
pkg_check_modules(HIREDIS REQUIRED IMPORTED_TARGET hiredis)
add_library(kumite_redis STATIC
  redis_connection.cpp
  redis_publisher.cpp
  redis_reader.cpp
  redis_spectator_session.cpp
  redis_url.cpp)
target_link_libraries(kumite_redis PUBLIC kumite_stream kumite_peer PkgConfig::HIREDIS Threads::Threads)  # kumite_peer: recordEndName
