add_library(kumite_cli STATIC cli.cpp)
target_link_libraries(kumite_cli PUBLIC kumite_command_line)

add_executable(kumite main.cpp headless.cpp peer_main.cpp publish_option.cpp redis_spectate_main.cpp replay_main.cpp session_runner.cpp
               spectate_main.cpp stream_outputs.cpp)
target_link_libraries(kumite PRIVATE kumite_cli kumite_game kumite_peer kumite_redis kumite_replay kumite_version kumite_internal nlohmann_json::nlohmann_json)
if(KUMITE_BUILD_CLIENT)
  target_link_libraries(kumite PRIVATE kumite_client)
  target_compile_definitions(kumite PRIVATE KUMITE_HAS_CLIENT=1)
endif()
