# The SFML client (issue 4). Needs: the simulation (kumite_sim), the local Session backend
# (kumite_game), the command-line plumbing (kumite_cli), SFML 2.5, OpenGL and Xlib (to check
# for a display before SFML aborts without one).
# Debian packages: libsfml-dev libx11-dev libgl-dev (and fonts-dejavu-core at run time).
find_package(SFML 2.5 COMPONENTS graphics window system audio REQUIRED)
find_package(OpenGL REQUIRED)
find_package(X11 REQUIRED)

add_library(kumite_client STATIC
  camera.cpp
  capsule_mesh.cpp
  client_app.cpp
  client_main.cpp
  client_options.cpp
  controls.cpp
  display_check.cpp
  effects.cpp
  game_speed.cpp
  help_text.cpp
  highlights.cpp
  hit_sound.cpp
  hud.cpp
  input_event.cpp
  instant_replay_mode.cpp
  interpolate.cpp
  palette.cpp
  picking.cpp
  replay_mode.cpp
  replay_window.cpp
  scene_renderer.cpp
  screenshot.cpp
  script.cpp
  script_input.cpp)
# Headers are included as "client/...", "app/cli.h": the src/ folder is the include root.
target_include_directories(kumite_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(kumite_client
  PUBLIC kumite_sim kumite_game kumite_replay kumite_cli sfml-graphics sfml-window sfml-system sfml-audio
  PRIVATE OpenGL::GL X11::X11)
