#include "client/help_text.h"

namespace kumite::client {

std::vector<std::pair<std::string, std::string>> controlsHelp(bool swap_buttons) {
  const std::string l = swap_buttons ? "Right" : "Left", r = swap_buttons ? "Left" : "Right";
  return {
      {l + " / " + r + " click head or chest", "punch it with your left / right hand"},
      {l + " / " + r + " click elsewhere", "move that hand there (hold and move to adjust)"},
      {"Shift + click", "move there, never punch"},
      {"Drag your own hand", "move it with the mouse"},
      {"Click your own hand", "cancel its task"},
      {"W / S", "step forward / back"},
      {"F / E", "duck / rise (hold)"},
      {"A / D", "orbit the camera"},
      {"T / V / C", "top view / side view / normal view"},
      {"Up / Down, wheel", "tilt / zoom the camera"},
      {"1 2 3 4 5 6, + / -", "game speed 0.12x 0.16x 0.2x 0.35x 0.5x 1x"},
      {"Esc / Space", "pause with this help / pause"},
      {"R / Q", "new match / quit (when paused or over)"},
      {"F3 / M / F12", "performance overlay / mute / screenshot"},
  };
}

}  // namespace kumite::client
