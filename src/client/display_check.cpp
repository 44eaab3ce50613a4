#include "client/display_check.h"

#include <X11/Xlib.h>
#include <cstdlib>

namespace kumite::client {

std::optional<std::string> displayProblem() {
  const char* name = std::getenv("DISPLAY");
  if (name == nullptr || *name == '\0') return std::string("DISPLAY is not set");
  Display* d = XOpenDisplay(nullptr);
  if (d == nullptr) return "cannot open display '" + std::string(name) + "'";
  XCloseDisplay(d);
  return std::nullopt;
}

}  // namespace kumite::client
