add_library(kumite_game STATIC local_session.cpp)
target_link_libraries(kumite_game PUBLIC kumite_control)

# The peer backend (issue 5): lockstep over ENet. Its internal headers are included as
# "game/..." (kumite_internal, private: targets that include them link it too); it needs the
# net library (wire format, transport) on top of the game layer, and the replay library to
# save its match record.
add_library(kumite_peer STATIC
  hash_checks.cpp
  peer_link.cpp
  peer_match.cpp
  peer_planner.cpp
  peer_session.cpp
  peer_sync.cpp)
target_link_libraries(kumite_peer PUBLIC kumite_game kumite_net kumite_replay PRIVATE kumite_internal)

# The match stream (spectators, Redis fan-out, match records, replays): its codec, the
# follower that turns entries back into states, and the builder that cuts a match into
# entries. textProblem (printable UTF-8) comes from the wire format. The HUD tasks' codec is
# here too: the stream's tasks share its path encoding, and the peer backend links this.
add_library(kumite_stream STATIC
  hud_tasks.cpp
  match_stream.cpp
  stream_builder.cpp
  stream_follower.cpp)
target_link_libraries(kumite_stream PUBLIC kumite_game kumite_net PRIVATE kumite_internal)

# Match records and replays (issue 11): the record file (version 2 is the match stream in a
# file; version 1 is still read), the recorder and keeper every mode saves through, the
# replay backend with its seeking, the re-simulation that checks a record, and the instant
# replay.
add_library(kumite_replay STATIC
  instant_replay.cpp
  match_record.cpp
  match_recorder.cpp
  record_file.cpp
  record_keeper.cpp
  replay_folder.cpp
  replay_player.cpp
  replay_session.cpp
  replay_timeline.cpp
  replay_verify.cpp)
target_link_libraries(kumite_replay PUBLIC kumite_stream nlohmann_json::nlohmann_json PRIVATE kumite_internal kumite_version)

# The Redis fan-out of the match stream (issue 10 part 4): redis:// addresses, a publisher
# and a reader, each on its own thread, over Debian's hiredis.
pkg_check_modules(HIREDIS REQUIRED IMPORTED_TARGET hiredis)
add_library(kumite_redis STATIC
  redis_connection.cpp
  redis_publisher.cpp
  redis_reader.cpp
  redis_spectator_session.cpp
  redis_url.cpp)
target_link_libraries(kumite_redis PUBLIC kumite_stream kumite_peer PkgConfig::HIREDIS Threads::Threads  # kumite_peer: recordEndName
                      PRIVATE kumite_internal)

# Spectators (issue 10) are part of the peer backend: the host's hub of spectator channels
# and the spectator's session carry the match stream, deflated with zlib (Debian's
# zlib1g-dev) when that is smaller.
find_package(ZLIB REQUIRED)
target_sources(kumite_peer PRIVATE spectator_hub.cpp spectator_session.cpp stream_payload.cpp)
target_link_libraries(kumite_peer PUBLIC kumite_stream ZLIB::ZLIB)
