#pragma once
// What the host tells a friend, taken from the host's own messages ("on the same network:
// kumite join LAN-ADDRESS", "tell your friend:  kumite join ADDRESS   or   kumite join CODE",
// or the match code to join by when no router forwards the port), so the host's window can show it until the friend is in and
// copy each command to the clipboard with a button.

#include <optional>
#include <string>
#include <vector>

namespace kumite::client {

/// The invitation to a friend.
struct Invite {
  std::string text;  ///< the message as the host printed it
  std::vector<std::string>
      commands;  ///< the friend's commands in it ("kumite join 203.0.113.7:7777", "kumite join CODE --code-out")

  /// Adds `other`'s commands not here yet (the host says them in several messages).
  void merge(const Invite& other);
  /// True if a command joins by match code (not by an address).
  bool hasCode() const;
};

/// The invitation in a message of the host's session; nullopt when the message is none.
std::optional<Invite> inviteOf(const std::string& message);

/// A Copy button of the host's invitation panel, in window pixels.
struct InviteButton {
  std::size_t command = 0;  ///< which of Invite::commands it copies
  float x = 0, y = 0, w = 0, h = 0;
};

/// The panel's Copy buttons for `invite` in a window `width` x `height`.
std::vector<InviteButton> inviteButtons(const Invite& invite, int width, int height);

}  // namespace kumite::client
