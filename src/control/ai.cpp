#include "kumite/control/ai.h"

#include <algorithm>
#include <cmath>

#include "kumite/control/costs.h"
#include "kumite/sim/scenario.h"

namespace kumite {
namespace {

double unit(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

}  // namespace

AiCommander::AiCommander(const Model& model, int fighter, int level, std::uint64_t seed)
    : model_(model), fighter_(fighter), level_(std::clamp(level, 1, 3)), seed_(mix64(seed ^ (0xa1ull + static_cast<std::uint64_t>(fighter)))) {}

int AiCommander::generations() const { return model_.ai[static_cast<std::size_t>(level_ - 1)].generations; }

void AiCommander::decide(const World& world, const FighterTasks& opponent_tasks, FighterTasks& tasks, double& rail) {
  const AiLevel& lv = model_.ai[static_cast<std::size_t>(level_ - 1)];
  const std::uint32_t frame = world.frame();
  const int me = fighter_, them = 1 - fighter_;
  const int task_frames = static_cast<int>(std::lround(model_.paper.tau_max_task / model_.paper.dt));
  auto active = [&](const Task& t) { return taskActive(t, frame, task_frames); };
  auto roll = [&](std::uint64_t salt) { return unit(mix64(seed_ ^ mix64(frame * 0x9e37ull + salt))); };

  // Distance: keep the pelvises at a striking range just outside the distance at which the
  // two guards touch (about 0.75 m), drifting in and out a little.
  const double gap = std::abs(world.boneCenter(them, model_.pelvis).x() - world.boneCenter(me, model_.pelvis).x());
  const double wanted = 0.77 + 0.05 * std::sin(frame * 0.05 + static_cast<double>(seed_ % 7));
  rail = std::clamp((gap - wanted) * 6.0, -1.0, 1.0);

  // Block an incoming punch with the hand nearer to its path, after the level's
  // reaction time and with its chance (decided once per punch).
  for (int h = 0; h < 2; ++h) {
    const Task& incoming = opponent_tasks[static_cast<std::size_t>(h)];
    if (incoming.kind != TaskKind::Punch || !active(incoming)) continue;
    if (incoming.start_frame != seen_incoming_) {
      seen_incoming_ = incoming.start_frame;
      blocking_incoming_ = roll(11 + static_cast<std::uint64_t>(h)) < lv.block_chance;
    }
    if (!blocking_incoming_ || frame < incoming.start_frame + static_cast<std::uint32_t>(lv.reaction_frames)) continue;
    // Intercept: every frame, put a hand on the segment from the target to the attacking
    // fist where it is now, at the point nearest to the hand (at least 8 cm out, short of the
    // fist), with the hand nearer to it: the fist has to pass there, and the hand tracks the
    // fist's real path rather than the straight line an optimizer steers around. With the
    // cover held, kumite-bench quality --only block: 70% of punches score; with a fixed point
    // on the target-to-shoulder line 88%, with both hands intercepting 78%, re-aimed every
    // other frame 74%; without the cover 100%.
    const Eigen::Vector3d guarded = punchPoint(world, me, incoming.target);
    const Eigen::Vector3d fist = world.handPosition(them, h);
    const Eigen::Vector3d line = (fist - guarded).normalized();
    const double reach = std::max(0.08, (fist - guarded).norm() - 0.05);
    auto onLine = [&](int hand) {
      const double s = std::clamp((world.handPosition(me, hand) - guarded).dot(line), 0.08, reach);
      return Eigen::Vector3d(guarded + s * line);
    };
    // A hand in the middle of its own punch keeps punching; the other one blocks.
    auto punching = [&](int hand) { return tasks[static_cast<std::size_t>(hand)].kind == TaskKind::Punch && active(tasks[static_cast<std::size_t>(hand)]); };
    int blocker = (world.handPosition(me, 0) - onLine(0)).norm() < (world.handPosition(me, 1) - onLine(1)).norm() ? 0 : 1;
    if (punching(blocker)) blocker = 1 - blocker;
    if (punching(blocker)) continue;
    Task& t = tasks[static_cast<std::size_t>(blocker)];
    t = Task::move(onLine(blocker), frame);
  }

  // Between punches, hold a cover: a free hand on the line from the own head to the
  // opponent's shoulder on that side, the line its straight punch takes. A punch lands in
  // four frames from a guard in reach, faster than a hand can get to the line after seeing
  // it start (kumite-bench quality --only block), so a cover is taken in advance. Decided
  // per hand for each 15-frame segment with the level's chance.
  if (gap < 0.9)
    for (int h = 0; h < 2; ++h) {
      Task& t = tasks[static_cast<std::size_t>(h)];
      if (active(t) && !(t.kind == TaskKind::Move && frame >= t.start_frame + 10)) continue;
      const std::uint64_t segment = frame / 15;
      if (unit(mix64(seed_ ^ mix64(segment * 0x51ull + 61 + static_cast<std::uint64_t>(h)))) >= lv.cover_chance) continue;
      const int their_hand = model_.hand[static_cast<std::size_t>(1 - h)];
      const int shoulder = model_.bones[static_cast<std::size_t>(model_.bones[static_cast<std::size_t>(their_hand)].parent)].parent;
      const Eigen::Vector3d head = punchPoint(world, me, HitTarget::Head);
      const Eigen::Vector3d line = (world.bonePose(them, shoulder).position - head).normalized();
      t = Task::move(head + 0.2 * line, frame);
    }

  // Punch when the timer allows and the opponent is in reach, at the more open target.
  const bool busy = (tasks[0].kind == TaskKind::Punch && active(tasks[0])) || (tasks[1].kind == TaskKind::Punch && active(tasks[1]));
  if (!busy && frame >= next_punch_frame_ && gap < 0.9) {
    const Eigen::Vector3d head = world.boneCenter(them, model_.head);
    double guard_height = 0;
    for (int h = 0; h < 2; ++h) guard_height += world.handPosition(them, h).z() / 2;
    const HitTarget target = guard_height < head.z() - 0.12 || roll(21) < 0.5 ? HitTarget::Head : HitTarget::Chest;
    int hand = next_hand_;
    if (tasks[static_cast<std::size_t>(hand)].kind == TaskKind::Move && active(tasks[static_cast<std::size_t>(hand)])) hand = 1 - hand;
    tasks[static_cast<std::size_t>(hand)] = Task::punch(target, frame);
    next_hand_ = roll(31) < 0.6 ? 1 - hand : hand;
    next_punch_frame_ = frame + static_cast<std::uint32_t>(lv.punch_interval * (0.7 + 0.6 * roll(41)));
  }
}

}  // namespace kumite
