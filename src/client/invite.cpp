#include "client/invite.h"

#include <algorithm>
#include <cctype>

namespace kumite::client {

std::optional<Invite> inviteOf(const std::string& message) {
  std::string lower = message;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower.find("tell your friend") == std::string::npos && lower.find("on the same network") == std::string::npos)
    return std::nullopt;
  Invite in;
  in.text = message;
  const std::string join = "kumite join ";
  for (std::size_t at = message.find(join); at != std::string::npos; at = message.find(join, at + join.size())) {
    std::size_t end = at + join.size();
    while (end < message.size() && !std::isspace(static_cast<unsigned char>(message[end]))) ++end;
    if (end == at + join.size()) continue;
    std::string command = message.substr(at, end - at);
    if (message.compare(end, 11, " --code-out") == 0) command += " --code-out";
    in.commands.push_back(command);
  }
  if (in.commands.empty()) return std::nullopt;
  return in;
}

void Invite::merge(const Invite& other) {
  for (const std::string& c : other.commands)
    if (std::find(commands.begin(), commands.end(), c) == commands.end()) commands.push_back(c);
  text += (text.empty() ? "" : "\n") + other.text;
}

bool Invite::hasCode() const {
  const std::size_t word = std::string("kumite join ").size();
  return std::any_of(commands.begin(), commands.end(), [&](const std::string& c) {
    const std::string target = c.substr(word, c.find(' ', word) - word);
    return target.find_first_of(".:[") == std::string::npos;
  });
}

std::vector<InviteButton> inviteButtons(const Invite& invite, int width, int height) {
  // The panel: 760 x (70 + 40 per command) at 720 lines, centred, a third down the window.
  const float s = std::max(0.6f, float(height) / 720.f), x = (float(width) - 760 * s) / 2, y = float(height) * 0.3f;
  std::vector<InviteButton> b;
  for (std::size_t i = 0; i < invite.commands.size(); ++i)
    b.push_back({i, x + 620 * s, y + (52 + 40 * float(i)) * s, 120 * s, 32 * s});
  return b;
}

}  // namespace kumite::client
