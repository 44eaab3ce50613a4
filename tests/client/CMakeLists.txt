# Client tests (issue 4): unit tests of the pure parts (no window, no display), and shell
# tests that run the real binary under Xvfb and check its screenshots with png_probe.
# KUMITE_CLIENT_BINARY may name the program under test; by default the kumite target.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(client_tests
  camera_test.cpp
  controls_test.cpp
  drawing_test.cpp
  hud_arms_test.cpp
  interpolate_test.cpp
  invite_test.cpp
  menu_test.cpp
  options_test.cpp
  palette_test.cpp
  picking_test.cpp
  script_test.cpp
  settings_test.cpp
  summary_test.cpp
  tutorial_test.cpp
  recording_session.cpp)
target_link_libraries(client_tests PRIVATE kumite_test_support kumite_client kumite_internal)
target_include_directories(client_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
catch_discover_tests(client_tests TEST_PREFIX "client: ")

# Reads a PNG and answers questions about its pixels (used by the shell tests).
add_executable(png_probe png_probe.cpp)
target_link_libraries(png_probe PRIVATE kumite_options sfml-graphics)

if(NOT DEFINED KUMITE_CLIENT_BINARY)
  set(KUMITE_CLIENT_BINARY $<TARGET_FILE:kumite>)
endif()
add_test(NAME "client: window, screenshots and scripted input"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/window_test.sh ${KUMITE_CLIENT_BINARY} $<TARGET_FILE:png_probe>
                 ${CMAKE_CURRENT_SOURCE_DIR}/../../data)
# 77: Xvfb is not installed (the test cannot run here, which is not a failure).
set_tests_properties("client: window, screenshots and scripted input" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME "client: settings saved and read, F11, F12 to the pictures folder, key bindings, fonts"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/settings_window_test.sh ${KUMITE_CLIENT_BINARY} $<TARGET_FILE:png_probe>)
set_tests_properties("client: settings saved and read, F11, F12 to the pictures folder, key bindings, fonts"
                     PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME "client: the main menu reaches the modes and saves settings"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/menu_window_test.sh ${KUMITE_CLIENT_BINARY} $<TARGET_FILE:png_probe>)
set_tests_properties("client: the main menu reaches the modes and saves settings" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# Under ASan the window test runs without the leak check: Mesa's software GL under Xvfb keeps
# LLVM allocations until exit, in a module unloaded before LeakSanitizer can name it (so no
# suppression matches). Memory errors are still caught; the client's unit tests keep it.
if(KUMITE_SANITIZE)
  set_property(TEST "client: window, screenshots and scripted input" APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  set_property(TEST "client: settings saved and read, F11, F12 to the pictures folder, key bindings, fonts"
               APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  set_property(TEST "client: the main menu reaches the modes and saves settings" APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
add_test(NAME "client: the match summary appears at the end, replays a hit, saves the record, Rematch starts anew, Menu opens the main menu"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/summary_window_test.sh ${KUMITE_CLIENT_BINARY} $<TARGET_FILE:png_probe>
                 ${CMAKE_CURRENT_SOURCE_DIR}/../../data)
set_tests_properties("client: the match summary appears at the end, replays a hit, saves the record, Rematch starts anew, Menu opens the main menu"
                     PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
if(KUMITE_SANITIZE)
  set_property(TEST "client: the match summary appears at the end, replays a hit, saves the record, Rematch starts anew, Menu opens the main menu"
               APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
add_test(NAME "client: practice partners only guard, block or punch and nothing ends the round; a script completes the tutorial, a skipped step holds it"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/practice_window_test.sh ${KUMITE_CLIENT_BINARY} ${CMAKE_CURRENT_SOURCE_DIR}/../../data)
set_tests_properties("client: practice partners only guard, block or punch and nothing ends the round; a script completes the tutorial, a skipped step holds it"
                     PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
if(KUMITE_SANITIZE)
  set_property(TEST "client: practice partners only guard, block or punch and nothing ends the round; a script completes the tutorial, a skipped step holds it"
               APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
add_test(NAME "client: the host's window shows the match code to tell the friend and Copy puts it on the clipboard"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/invite_window_test.sh ${KUMITE_CLIENT_BINARY} ${CMAKE_CURRENT_SOURCE_DIR}/../../data)
set_tests_properties("client: the host's window shows the match code to tell the friend and Copy puts it on the clipboard"
                     PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
