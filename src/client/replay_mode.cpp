#include "client/replay_mode.h"

#include <SFML/Graphics/RectangleShape.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "game/replay_timeline.h"

namespace kumite::client {
namespace {

constexpr double kSeekSeconds = 5;
constexpr double kPanRate = 1.2;              // m/s of real time, W/S
constexpr double kDisplaySeconds = 1.0 / 30;  // one display frame of a stepped run
const Rgb kGrey{190, 194, 204};

void box(sf::RenderTarget& t, float x, float y, float w, float h, sf::Color c) {
  sf::RectangleShape r({std::max(0.f, w), std::max(0.f, h)});
  r.setPosition(x, y);
  r.setFillColor(c);
  t.draw(r);
}

sf::Color colour(const Rgb& c, sf::Uint8 alpha = 255) { return sf::Color(c.r, c.g, c.b, alpha); }

std::string clock(std::uint32_t frame, double dt) {
  const double t = frame * dt;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d:%04.1f", int(t / 60), std::fmod(t, 60.0));
  return buf;
}

std::string speedText(double s) {
  char buf[16];
  std::snprintf(buf, sizeof buf, s < 1 ? "%.2fx" : "%.1fx", s);
  return buf;
}

std::string taskText(const Task& t) {
  switch (t.kind) {
    case TaskKind::Null: return "guard";
    case TaskKind::Move: return "move";
    case TaskKind::Punch:
      return std::string(t.path.curved() ? "curve " : "punch ") + (t.target == HitTarget::Head ? "head" : "chest");
  }
  return "?";
}

}  // namespace

TimelineBar TimelineBar::of(const Viewport& v) {
  const float s = std::max(0.6f, float(v.height) / 720.f);
  TimelineBar b;
  b.x = 18 * s;
  b.width = float(v.width) - 36 * s;
  b.height = 12 * s;
  b.y = float(v.height) - 44 * s - 26 * s;
  return b;
}

bool TimelineBar::contains(double px, double py) const {
  const double slack = 8;
  return px >= x - slack && px <= x + width + slack && py >= y - slack && py <= y + height + slack;
}

std::uint32_t TimelineBar::frameAt(double px, std::uint32_t first, std::uint32_t last) const {
  const double f = std::clamp((px - x) / std::max(1.f, width), 0.0, 1.0);
  return first + static_cast<std::uint32_t>(std::lround(f * double(last - first)));
}

ReplayMode::ReplayMode(ReplaySession& session, const Palette& palette, std::array<std::string, 2> names)
    : session_(session), palette_(palette), names_(std::move(names)) {}

void ReplayMode::seek(std::int64_t frame) {
  session_.seek(frame);
  slowest_seek_ms_ = std::max(slowest_seek_ms_, session_.lastSeekMs());
  ++seeks_;
}

void ReplayMode::stepSpeed(int direction) {
  const double now = session_.gameSpeed();
  double next = now;
  if (direction > 0) {
    for (double s : kReplaySpeeds)
      if (s > now + 1e-9) {
        next = s;
        break;
      }
  } else {
    for (auto it = kReplaySpeeds.rbegin(); it != kReplaySpeeds.rend(); ++it)
      if (*it < now - 1e-9) {
        next = *it;
        break;
      }
  }
  session_.setGameSpeed(next);
}

bool ReplayMode::handle(const InputEvent& e, const Viewport& viewport) {
  const TimelineBar bar = TimelineBar::of(viewport);
  const std::uint32_t first = session_.firstFrame(), last = session_.lastFrame(), now = session_.current().frame;
  const std::int64_t step = std::lround(kSeekSeconds / session_.model().paper.dt);
  switch (e.kind) {
    case InputKind::MouseDown:
      if (e.button == sf::Mouse::Left && bar.contains(e.x, e.y)) {
        dragging_ = true;
        seek(bar.frameAt(e.x, first, last));
      }
      return true;  // a replay takes no commands: clicks never reach the controls
    case InputKind::MouseMove:
      if (dragging_) seek(bar.frameAt(e.x, first, last));
      return dragging_;
    case InputKind::MouseUp: dragging_ = false; return true;
    case InputKind::KeyUp:
      if (e.key == sf::Keyboard::W || e.key == sf::Keyboard::S) {
        move_ = 0;
        return true;
      }
      return false;
    case InputKind::KeyDown: break;
    default: return false;
  }
  switch (e.key) {
    case sf::Keyboard::Left: seek(std::int64_t(now) - (e.shift ? 1 : step)); return true;
    case sf::Keyboard::Right: seek(std::int64_t(now) + (e.shift ? 1 : step)); return true;
    case sf::Keyboard::Comma:
      session_.setPaused(true);
      seek(std::int64_t(now) - 1);
      return true;
    case sf::Keyboard::Period:
      session_.setPaused(true);
      seek(std::int64_t(now) + 1);
      return true;
    case sf::Keyboard::Home: seek(first); return true;
    case sf::Keyboard::End: seek(last); return true;
    case sf::Keyboard::Add:
    case sf::Keyboard::Equal: stepSpeed(+1); return true;
    case sf::Keyboard::Subtract:
    case sf::Keyboard::Hyphen: stepSpeed(-1); return true;
    case sf::Keyboard::Tab: session_.setViewpoint(1 - session_.localFighter()); return true;
    case sf::Keyboard::W: move_ = +1; return true;
    case sf::Keyboard::S: move_ = -1; return true;
    case sf::Keyboard::F: pan_.setZero(); return true;
    case sf::Keyboard::R: seek(first); return true;  // "new match" in play: from the start here
    default: break;
  }
  if (e.key >= sf::Keyboard::Num1 && e.key <= sf::Keyboard::Num8) {
    session_.setGameSpeed(kReplaySpeeds[static_cast<std::size_t>(e.key - sf::Keyboard::Num1)]);
    return true;
  }
  if (e.key >= sf::Keyboard::Numpad1 && e.key <= sf::Keyboard::Numpad8) {
    session_.setGameSpeed(kReplaySpeeds[static_cast<std::size_t>(e.key - sf::Keyboard::Numpad1)]);
    return true;
  }
  return false;
}

void ReplayMode::tick(double wall_seconds) {
  pan_ += double(move_) * kPanRate * wall_seconds * forward_;
  display_accum_ += wall_seconds / kDisplaySeconds;
  display_frames_ += static_cast<std::uint32_t>(display_accum_);
  display_accum_ -= std::floor(display_accum_);
}

bool ReplayMode::drive(double) {
  // A stepped run passes one display frame of real time per step, whatever the speed, so
  // 4x shows four frames' progress per step and 0.5x half of one.
  tick(kDisplaySeconds);
  session_.update(kDisplaySeconds);
  return true;
}

void ReplayMode::placeCamera(Eigen::Vector3d& pivot, Eigen::Vector3d& forward) {
  forward_ = forward;
  pivot += pan_;
}

void ReplayMode::draw(sf::RenderTarget& t, const Viewport& v) {
  const float s = std::max(0.6f, float(v.height) / 720.f);
  const float W = float(v.width);
  const double dt = session_.model().paper.dt;
  const std::uint32_t first = session_.firstFrame(), last = session_.lastFrame(), now = session_.current().frame;
  const TimelineBar bar = TimelineBar::of(v);

  // The bar: played part in the player's colour, keyframes as ticks, the players' desyncs red.
  box(t, bar.x, bar.y, bar.width, bar.height, sf::Color(255, 255, 255, 45));
  const float span = float(std::max<std::uint32_t>(1, last - first));
  const auto px = [&](std::uint32_t f) { return bar.x + bar.width * float(f - std::min(f, first)) / span; };
  box(t, bar.x, bar.y, px(now) - bar.x, bar.height, colour(palette_.player, 200));
  for (const auto& k : session_.timeline().keyframes())
    box(t, px(k.frame), bar.y + bar.height * 0.65f, 1, bar.height * 0.35f, sf::Color(0, 0, 0, 120));
  for (const StreamEntry& e : session_.timeline().entries())
    if (const auto* d = std::get_if<StreamDesync>(&e))
      box(t, px(d->frame) - 1, bar.y - 3 * s, 3, bar.height + 6 * s, colour(palette_.hit));
  box(t, px(now) - 2 * s, bar.y - 4 * s, 4 * s, bar.height + 8 * s, colour(palette_.text));

  const std::string when = clock(now - first, dt) + " / " + clock(last - first, dt);
  hud_.label(t, when, bar.x, bar.y - 24 * s, unsigned(15 * s), palette_.text);
  // The other fighter's tasks: the window's own HUD line shows the viewpoint's.
  const int other = 1 - session_.localFighter();
  const auto tasks = session_.tasks()[static_cast<std::size_t>(other)];
  hud_.label(t,
             names_[static_cast<std::size_t>(other)] + ": left hand " + taskText(tasks[0]) + ", right hand " + taskText(tasks[1]),
             bar.x + bar.width, bar.y - 24 * s, unsigned(15 * s),
             palette_.opponent == Rgb{} ? kGrey : lighter(palette_.opponent, 0.4), false, 1.f);

  // Banner: what this is, where, how fast.
  std::string banner =
      "REPLAY  " + names_[0] + " vs " + names_[1] + "   frame " + std::to_string(now) + "   " + speedText(session_.gameSpeed());
  if (session_.paused()) banner += "  paused";
  banner += "   (played at " + speedText(session_.recordedSpeed()) + ")";
  box(t, W / 2 - 330 * s, 42 * s, 660 * s, 30 * s, sf::Color(10, 12, 20, 170));
  hud_.label(t, banner, W / 2, 47 * s, unsigned(16 * s), palette_.text, true, 0.5f);
  if (move_ != 0 || pan_.squaredNorm() > 0)
    hud_.label(t, "free camera (F: follow again)", W / 2, 76 * s, unsigned(14 * s), kGrey, false, 0.5f);
}

std::string ReplayMode::reportFields() const {
  char buf[200];
  std::snprintf(buf, sizeof buf, " replay_first=%u replay_last=%u viewpoint=%d seeks=%d slowest_seek_ms=%.2f pan=%.2f",
                session_.firstFrame(), session_.lastFrame(), session_.localFighter(), seeks_, slowest_seek_ms_, pan_.norm());
  return buf;
}

}  // namespace kumite::client
