add_library(kumite_control STATIC
  ai.cpp
  ai_duck.cpp
  sparring.cpp
  aim.cpp
  cmaes.cpp
  costs.cpp
  plan.cpp
  planner.cpp
  punch_path.cpp
  screen.cpp
  task.cpp
  thread_pool.cpp)
target_link_libraries(kumite_control PUBLIC kumite_sim kumite_rng Threads::Threads)

# The named random streams stand alone (no Bullet): the network conditioner uses them too.
add_library(kumite_rng STATIC rng.cpp)
target_link_libraries(kumite_rng PUBLIC kumite_options)
