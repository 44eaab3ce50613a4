#include "kumite/control/ai.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kumite/sim/scenario.h"
#include "kumite/sim/scoring.h"

namespace kumite {
namespace {

// A fist is a threat when it closes on one of the fighter's targets at kThreatSpeed or more
// (a guard's hand drifts at a few cm/s; a punch passes 1 m/s in its first frame), from no
// farther than a punch reaches, on a line that passes near the target.
constexpr double kThreatSpeed = 1.0;  // m/s
constexpr double kThreatReach = 0.8;  // m, fist to target
constexpr double kThreatMiss = 0.3;   // m, target to the fist's line of travel
// The punch starts while the step in is still closing this last bit of the distance.
constexpr double kStrikeLead = 0.06;  // m

}  // namespace

std::uint64_t aiSeed(std::uint64_t match_seed, int fighter) {
  return match_seed * 0x100000001b3ull + static_cast<std::uint64_t>(10 + fighter) + 1;
}

SeenThreat readThreat(const SeenFighter& seen, int hand, const SeenFighter& own, double ahead_s) {
  const double min_speed = kThreatSpeed;
  SeenThreat t;
  const Eigen::Vector3d& p = seen.hand[static_cast<std::size_t>(hand)];
  const Eigen::Vector3d& v = seen.hand_velocity[static_cast<std::size_t>(hand)];
  const double speed = v.norm();
  if (speed < min_speed) return t;
  const Eigen::Vector3d dir = v / speed;
  double soonest = std::numeric_limits<double>::infinity();
  for (const HitTarget target : {HitTarget::Head, HitTarget::Chest}) {
    const Eigen::Vector3d d = own.point(target) - p;
    const double dist = d.norm(), along = d.dot(dir);
    if (dist > kThreatReach || along <= 0) continue;
    const double closing = v.dot(d) / std::max(dist, 1e-9);
    if (closing < min_speed || (d - along * dir).norm() > kThreatMiss) continue;
    const double eta = dist / closing;
    if (eta >= soonest) continue;
    soonest = eta;
    t.incoming = true;
    t.target = target;
    // Where the fist is by now, had it kept going (never past the target).
    t.fist = p + dir * std::min(speed * ahead_s, std::max(0.0, along - 0.05));
  }
  return t;
}

AiCommander::AiCommander(const Model& model, int fighter, int level, std::uint64_t seed)
    : model_(model),
      fighter_(fighter),
      level_(std::clamp(level, 1, 3)),
      seed_(mix64(seed ^ (0xa1ull + static_cast<std::uint64_t>(fighter)))),
      lifecycle_(model),
      duck_(model, level_, seed_) {}

int AiCommander::generations() const { return model_.ai[static_cast<std::size_t>(level_ - 1)].generations; }

void AiCommander::decide(const World& world, FighterTasks& tasks, double& rail) { decide(Screen::of(world), tasks, rail); }

void AiCommander::decide(const Screen& screen, FighterTasks& tasks, double& rail) {
  const AiLevel& lv = model_.ai[static_cast<std::size_t>(level_ - 1)];
  const std::uint32_t frame = screen.frame;
  const auto me = static_cast<std::size_t>(fighter_), them = 1 - me;
  auto active = [&](const Task& t) { return lifecycle_.active(t, frame); };
  auto roll = [&](std::uint64_t salt) { return unitOfHash(mix64(seed_ ^ mix64(frame * 0x9e37ull + salt))); };

  // Perception: the opponent as it was reaction_frames ago (a jump in frames — a new match,
  // a loaded snapshot — starts the memory afresh); its own body as it is now.
  if (!history_.empty() && history_.back().frame + 1 != frame) history_.clear();
  history_.push_back(screen);
  while (history_.size() > static_cast<std::size_t>(lv.reaction_frames) + 1) history_.pop_front();
  const Screen& seen = history_.front();
  const SeenFighter& opp = seen.fighters[them];
  const SeenFighter& own = screen.fighters[me];
  const double delay_s = static_cast<double>(frame - seen.frame) * model_.paper.dt;
  duck_.decide(opp, own, seen.frame, frame, delay_s);
  auto punching = [&](int hand) {
    return tasks[static_cast<std::size_t>(hand)].kind == TaskKind::Punch && active(tasks[static_cast<std::size_t>(hand)]);
  };
  const bool busy = punching(0) || punching(1);
  // A cover for own hand h: on the line from its head to the opponent's shoulder facing it,
  // the line the opponent's straight punch from that side takes.
  auto cover = [&](int h) {
    const int their_hand = model_.hand[static_cast<std::size_t>(1 - h)];
    const auto shoulder = static_cast<std::size_t>(
        model_.bones[static_cast<std::size_t>(model_.bones[static_cast<std::size_t>(their_hand)].parent)].parent);
    return Task::move(own.head + 0.2 * (opp.pivot[shoulder] - own.head).normalized(), frame);
  };

  // Block a fist it sees coming with the hand nearer to its path, with the level's chance
  // (decided once per punch); one it does not block it slips (below).
  bool slip = false;
  for (int h = 0; h < 2; ++h) {
    const SeenThreat threat = readThreat(opp, h, own, delay_s);
    if (!threat.incoming) continue;
    const auto uh = static_cast<std::size_t>(h);
    if (static_cast<std::int64_t>(seen.frame) > last_incoming_[uh] + kNewPunchFrames) {
      blocking_[uh] = roll(11 + static_cast<std::uint64_t>(h)) < lv.block_chance;
      ++seen_count_;
      block_count_ += blocking_[uh];
    }
    last_incoming_[uh] = seen.frame;
    if (!blocking_[uh]) {
      slip = true;
      continue;
    }
    // Intercept: every frame, put a hand on the segment from the target to where the fist
    // must be now, at the point nearest to the hand (at least 8 cm out, short of the fist):
    // the fist has to pass there, and the hand tracks the fist's real path rather than the
    // straight line an optimizer steers around.
    const Eigen::Vector3d& guarded = own.point(threat.target);
    const Eigen::Vector3d line = (threat.fist - guarded).normalized();
    const double reach = std::max(0.08, (threat.fist - guarded).norm() - 0.05);
    auto onLine = [&](int hand) {
      const double s = std::clamp((own.hand[static_cast<std::size_t>(hand)] - guarded).dot(line), 0.08, reach);
      return Eigen::Vector3d(guarded + s * line);
    };
    // A hand in the middle of its own punch keeps punching; the other one blocks.
    int blocker = (own.hand[0] - onLine(0)).norm() < (own.hand[1] - onLine(1)).norm() ? 0 : 1;
    if (punching(blocker)) blocker = 1 - blocker;
    if (punching(blocker)) {
      slip = true;
      continue;
    }
    tasks[static_cast<std::size_t>(blocker)] = Task::move(onLine(blocker), frame);
  }

  // Timing: an attack is due once punch_interval has passed and a hand has recovered from
  // its last scoring hit ([score] recovery_frames: a hit before then scores less).
  auto since = [&](int h) {
    const std::int32_t last = recoveryStart(model_.score, own.last_hit_frame, h);
    return last < 0 ? std::numeric_limits<std::int64_t>::max() : static_cast<std::int64_t>(frame) - last;
  };
  auto recovered = [&](int h) { return since(h) >= model_.score.recovery_frames; };
  const bool due = !busy && frame >= next_punch_frame_ && (recovered(0) || recovered(1));
  if (!due)
    due_since_ = -1;
  else if (due_since_ < 0)
    due_since_ = frame;
  // Counter: a level with counter_wait waits at home up to that long for the opponent to
  // throw. The moment it sees a fist fly at it (seen reaction_frames late), it steps in to
  // strike on that side, where the extended arm has left the head open; at home the fist
  // falls short.
  if (due && !stepping_in_) {
    int thrown = -1;
    for (int h = 0; h < 2 && lv.counter_wait > 0; ++h) {
      const auto uh = static_cast<std::size_t>(h);
      const Eigen::Vector3d to = own.head - opp.hand[uh];
      if (opp.hand_velocity[uh].dot(to.normalized()) >= kThreatSpeed) thrown = h;
    }
    if (lv.counter_wait == 0 || thrown >= 0 || static_cast<std::int64_t>(frame) >= due_since_ + lv.counter_wait) {
      stepping_in_ = true;
      counter_hand_ = thrown >= 0 ? 1 - thrown : -1;  // its hand on the side of the opponent's extended arm
      strike_cover_ = roll(51) < lv.strike_cover;
    }
  }

  // Footwork: to attack, step in to strike_gap, punch, and step out again to home_gap
  // (pelvis to pelvis), where a standing opponent's punches fall short; between attacks it
  // keeps that range. A fist it sees coming that it does not block, it slips: a step back.
  const auto pelvis = static_cast<std::size_t>(model_.pelvis);
  const double gap = std::abs(opp.center[pelvis].x() - own.center[pelvis].x());
  const double wanted = stepping_in_ || busy ? lv.strike_gap : lv.home_gap;
  rail = std::clamp((gap - wanted) * 6.0, -1.0, 1.0);
  if (slip && !stepping_in_ && !busy) rail = -1.0;

  // Between punches, hold a cover: a free hand on the line from the own head to the
  // opponent's shoulder on that side, the line its straight punch takes. A punch lands in
  // four frames from a guard in reach, faster than a hand can get to the line after seeing
  // it start (kumite-bench quality --only block), so a cover is taken in advance. Decided
  // per hand for each 15-frame segment with the level's chance.
  if (gap < lv.home_gap + 0.1)
    for (int h = 0; h < 2; ++h) {
      Task& t = tasks[static_cast<std::size_t>(h)];
      if (active(t) && !(t.kind == TaskKind::Move && frame >= t.start_frame + 10)) continue;
      const std::uint64_t segment = frame / 15;
      if (unitOfHash(mix64(seed_ ^ mix64(segment * 0x51ull + 61 + static_cast<std::uint64_t>(h)))) >= lv.cover_chance) continue;
      t = cover(h);
    }

  // Punch once the step in has brought the opponent into reach: a counter at the head on
  // the open side, otherwise at the more open target.
  if (stepping_in_ && !busy && gap < lv.strike_gap + kStrikeLead) {
    double guard_height = 0;
    for (int h = 0; h < 2; ++h) guard_height += opp.hand[static_cast<std::size_t>(h)].z() / 2;
    const HitTarget target =
        counter_hand_ >= 0 || guard_height < opp.head.z() - 0.12 || roll(21) < 0.5 ? HitTarget::Head : HitTarget::Chest;
    int hand = counter_hand_ >= 0 ? counter_hand_ : next_hand_;
    // A hand still recovering from its last hit scores less: take the other one if it has had longer.
    if (!recovered(hand) && since(1 - hand) > since(hand)) hand = 1 - hand;
    if (tasks[static_cast<std::size_t>(hand)].kind == TaskKind::Move && active(tasks[static_cast<std::size_t>(hand)]))
      hand = 1 - hand;
    tasks[static_cast<std::size_t>(hand)] = Task::punch(target, frame);
    // A fighter strikes with one hand and keeps the other up: it covers the line of the
    // opponent's punch on that side while its own arm is out (strike_cover, per attack).
    Task& other = tasks[static_cast<std::size_t>(1 - hand)];
    if (strike_cover_ && !(other.kind == TaskKind::Move && active(other) && frame < other.start_frame + 10))
      other = cover(1 - hand);
    next_hand_ = roll(31) < 0.6 ? 1 - hand : hand;
    next_punch_frame_ = frame + static_cast<std::uint32_t>(lv.punch_interval * (0.7 + 0.6 * roll(41)));
    stepping_in_ = false;
    counter_hand_ = -1;
  }
}

}  // namespace kumite
