add_library(kumite_control STATIC
  ai.cpp
  aim.cpp
  cmaes.cpp
  costs.cpp
  plan.cpp
  planner.cpp
  rng.cpp
  thread_pool.cpp)
target_link_libraries(kumite_control PUBLIC kumite_sim Threads::Threads)
