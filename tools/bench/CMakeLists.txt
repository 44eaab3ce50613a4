add_executable(kumite-bench main.cpp bench_ai.cpp bench_cmaes.cpp bench_common.cpp bench_physics.cpp bench_planner.cpp bench_quality.cpp bench_replay.cpp bench_tradeoff.cpp scripted_player.cpp)
target_link_libraries(kumite-bench PRIVATE kumite_cli kumite_game kumite_replay kumite_version kumite_internal nlohmann_json::nlohmann_json)
