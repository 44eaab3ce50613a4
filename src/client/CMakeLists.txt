# The SFML client (issue 4). Needs: the simulation (kumite_sim), the local Session backend
# (kumite_game), the shared command-line parsing (kumite_command_line), SFML 2.5, OpenGL and Xlib (to check
# for a display before SFML aborts without one).
# Debian packages: libsfml-dev libx11-dev libgl-dev libfontconfig-dev (and fonts-dejavu-core, or
# any scalable font, at run time).
find_package(SFML 2.5 COMPONENTS graphics window system audio REQUIRED)
find_package(OpenGL REQUIRED)
find_package(X11 REQUIRED)
find_package(Fontconfig REQUIRED)

add_library(kumite_client STATIC
  camera.cpp
  capsule_mesh.cpp
  client_app.cpp
  client_main.cpp
  client_options.cpp
  controls.cpp
  display_check.cpp
  effects.cpp
  font_lookup.cpp
  game_speed.cpp
  help_text.cpp
  highlights.cpp
  hit_sound.cpp
  hud.cpp
  hud_arms.cpp
  input_event.cpp
  invite.cpp
  instant_replay_mode.cpp
  interpolate.cpp
  key_bindings.cpp
  match_summary.cpp
  match_tally.cpp
  menu.cpp
  menu_window.cpp
  palette.cpp
  picking.cpp
  replay_mode.cpp
  replay_window.cpp
  scene_renderer.cpp
  screenshot.cpp
  script.cpp
  script_input.cpp
  settings_file.cpp
  tutorial.cpp)
# Headers are included as "client/...": kumite_internal gives the src/ root, privately.
target_link_libraries(kumite_client
  PUBLIC kumite_sim kumite_game kumite_replay kumite_command_line sfml-graphics sfml-window sfml-system sfml-audio
  PRIVATE kumite_internal OpenGL::GL X11::X11 Fontconfig::Fontconfig)
# Unity builds (CMAKE_UNITY_BUILD): scene_renderer.cpp's colour() overloads replay_mode.cpp's
# (both in anonymous namespaces), so it is compiled on its own.
set_source_files_properties(scene_renderer.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
