#include "client/instant_replay_mode.h"

#include <SFML/Graphics/RectangleShape.hpp>
#include <algorithm>
#include <cstdio>

namespace kumite::client {

InstantReplayMode::InstantReplayMode(InstantReplaySession& session, const Palette& palette)
    : session_(session), palette_(palette) {}

bool InstantReplayMode::handle(const InputEvent& e, const Viewport&) {
  if (e.kind != InputKind::KeyDown) {
    // While the replay runs, the mouse gives no commands (the match is not live).
    return session_.replaying() && (e.kind == InputKind::MouseDown || e.kind == InputKind::MouseUp);
  }
  if (e.key == sf::Keyboard::I) {
    if (session_.replaying())
      session_.stopReplay();
    else if (session_.startReplay())
      ++replays_;
    return true;
  }
  if (e.key >= sf::Keyboard::F5 && e.key <= sf::Keyboard::F7 && !session_.replaying()) {
    // The match summary's offer: its hardest hits again at normal speed.
    if (session_.replayHit(static_cast<std::size_t>(e.key - sf::Keyboard::F5))) ++replays_;
    return true;
  }
  if (e.key == sf::Keyboard::Escape && session_.replaying()) {
    session_.stopReplay();
    return true;
  }
  return false;
}

bool InstantReplayMode::drive(double wall_seconds) {
  const bool was = session_.replaying();
  if (!was && !session_.autoReplay()) return false;
  // The replay (or the check for an automatic one) runs through the session's clock; the live
  // match is stepped by the window only while no replay shows.
  session_.update(was ? wall_seconds : 0);
  if (session_.replaying() && !was) ++replays_;
  if (was) ++replayed_frames_;
  return was || session_.replaying();
}

std::uint32_t InstantReplayMode::scriptClock(std::uint32_t window_clock) const {
  // The window's clock counts the frame shown, a replayed one during a replay: count the live
  // match's frame instead, plus the frames spent replaying, so the clock runs on.
  return window_clock - session_.current().frame + session_.live().current().frame + replayed_frames_;
}

void InstantReplayMode::draw(sf::RenderTarget& t, const Viewport& v) {
  const float s = std::max(0.6f, float(v.height) / 720.f);
  const float W = float(v.width);
  if (!session_.replaying()) return;
  sf::RectangleShape panel({420 * s, 34 * s});
  panel.setPosition(W / 2 - 210 * s, 150 * s);  // below the HUD's notices
  panel.setFillColor(sf::Color(10, 12, 20, 190));
  t.draw(panel);
  hud_.label(t, "INSTANT REPLAY  1.0x   (I: back to the match)", W / 2, 156 * s, unsigned(17 * s), palette_.text, true, 0.5f);
}

std::string InstantReplayMode::reportFields() const {
  return std::string(" instant_replay=") + (session_.replaying() ? "1" : "0") + " instant_replays=" + std::to_string(replays_) +
         " live_frame=" + std::to_string(session_.live().current().frame);
}

}  // namespace kumite::client
