#include "kumite/control/task.h"

#include <cmath>

namespace kumite {

TaskLifecycle::TaskLifecycle(const Model& model) : frames_(static_cast<int>(std::lround(model.paper.tau_max_task / model.paper.dt))) {}

bool TaskLifecycle::active(const Task& task, std::uint32_t frame) const {
  return task.kind != TaskKind::Null && frame >= task.start_frame && frame < task.start_frame + static_cast<std::uint32_t>(frames_);
}

FighterTasks TaskLifecycle::activeAt(const FighterTasks& tasks, std::uint32_t frame) const {
  FighterTasks out = tasks;
  for (Task& t : out)
    if (!active(t, frame)) t = Task{};
  return out;
}

bool TaskLifecycle::landed(const Task& task, const HandState& hand) {
  return task.kind == TaskKind::Punch && hand.last_hit_frame >= static_cast<std::int32_t>(task.start_frame) && hand.last_hit_target == task.target;
}

bool TaskLifecycle::ended(const Task& task, const HandState& hand, std::uint32_t frame) const {
  // A task stamped for a later frame (network play: the next frame to plan) has not begun,
  // so it has not ended either.
  return task.kind != TaskKind::Null && (landed(task, hand) || frame >= task.start_frame + static_cast<std::uint32_t>(frames_));
}

void TaskLifecycle::expire(FighterTasks& tasks, const FighterState& fighter, std::uint32_t frame) const {
  for (std::size_t h = 0; h < 2; ++h)
    if (ended(tasks[h], fighter.hands[h], frame)) tasks[h] = Task{};
}

}  // namespace kumite
