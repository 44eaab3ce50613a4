#include "client/tutorial.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace kumite::client {
namespace {

// The angle between two yaws, in [0, pi].
double angleBetween(double a, double b) {
  double d = std::fmod(std::abs(a - b), 2 * std::numbers::pi);
  return d > std::numbers::pi ? 2 * std::numbers::pi - d : d;
}

}  // namespace

Tutorial::Tutorial(int local) : local_(local) {}

const std::vector<TutorialStep>& Tutorial::steps() {
  static const std::vector<TutorialStep> all{
      {"punch-head", "Punch the head with your left hand",
       "Left-click your partner's head. You say what the hand should do; the optimizer finds the motion. Land one punch."},
      {"punch-chest", "Punch the chest with your right hand", "Right-click your partner's chest, and land the punch."},
      {"block", "Drag a hand to block",
       "Press a mouse button on one of your own hands, drag it up in front of your face and let go: the hand goes there."},
      {"step", "Step with W and S", "Hold W to step towards your partner, then S to step back."},
      {"camera", "Turn the camera", "Hold A or D to orbit around the fighters (Up and Down tilt; T, V, C: top, side, orbit)."},
      {"speed", "Change the game speed",
       "Press + or - (or 1 to 6). Slow is easier to command; the paper's players liked 0.2x, then tried it faster."},
  };
  return all;
}

void Tutorial::begin(const TutorialView& v) {
  started_ = true;
  start_frame_ = v.frame;
  start_rail_ = max_rail_ = v.rail;
  start_yaw_ = v.camera_yaw;
  start_pitch_ = v.camera_pitch;
  start_speed_ = v.game_speed;
  stepped_in_ = false;
}

bool Tutorial::observe(const TutorialView& v) {
  if (done()) return false;
  if (!started_) begin(v);
  const std::string& name = steps()[step_].name;
  bool ok = false;
  const auto landed = [&](int hand, HitTarget target) {
    return std::any_of(v.hits.begin(), v.hits.end(), [&](const Hit& h) {
      return h.fighter == local_ && h.hand == hand && h.target == target && h.frame >= start_frame_;
    });
  };
  if (name == "punch-head") {
    ok = landed(0, HitTarget::Head);
  } else if (name == "punch-chest") {
    ok = landed(1, HitTarget::Chest);
  } else if (name == "block") {
    // A Move task given in this step, and the hand where it was sent.
    for (std::size_t h = 0; h < 2; ++h) {
      const Task& t = v.tasks[h];
      if (t.kind == TaskKind::Move && t.start_frame >= start_frame_ && (v.hands[h] - t.position).norm() < kBlockReach) ok = true;
    }
  } else if (name == "step") {
    max_rail_ = std::max(max_rail_, v.rail);
    if (max_rail_ >= start_rail_ + kStep) stepped_in_ = true;
    ok = stepped_in_ && v.rail <= max_rail_ - kStep;
  } else if (name == "camera") {
    ok = angleBetween(v.camera_yaw, start_yaw_) >= kTurn || std::abs(v.camera_pitch - start_pitch_) >= kTurn;
  } else if (name == "speed") {
    ok = std::abs(v.game_speed - start_speed_) > 1e-6;
  }
  if (!ok) return false;
  ++step_;
  started_ = false;
  if (!done()) begin(v);
  return true;
}

std::string Tutorial::progress() const {
  if (done() || steps()[step_].name != "step") return "";
  return std::string("towards: ") + (stepped_in_ ? "done" : "not yet") + "   back: not yet";
}

}  // namespace kumite::client
