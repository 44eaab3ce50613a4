#include "kumite/control/task.h"

#include <algorithm>
#include <cmath>

namespace kumite {

PunchPath PunchPath::through(const std::vector<Eigen::Vector3d>& points) {
  PunchPath path;
  if (points.empty()) return path;
  path.size = static_cast<std::uint8_t>(kPathPoints);
  std::vector<double> along(points.size(), 0.0);  // arc length at each point
  for (std::size_t i = 1; i < points.size(); ++i) along[i] = along[i - 1] + (points[i] - points[i - 1]).norm();
  std::size_t seg = 0;
  for (std::size_t k = 0; k < kPathPoints; ++k) {
    const double s = along.back() * static_cast<double>(k) / static_cast<double>(kPathPoints - 1);
    while (seg + 2 < points.size() && along[seg + 1] < s) ++seg;
    Eigen::Vector3d p = points[seg];
    if (seg + 1 < points.size() && along[seg + 1] > along[seg])
      p += (points[seg + 1] - points[seg]) * std::clamp((s - along[seg]) / (along[seg + 1] - along[seg]), 0.0, 1.0);
    for (int i = 0; i < 3; ++i) {
      const double c = std::isfinite(p[i]) ? std::clamp(p[i], -kMaxPathCoordinate, kMaxPathCoordinate) : 0.0;
      path.mm[k][static_cast<std::size_t>(i)] = static_cast<std::int16_t>(std::lround(c * 1000));
    }
  }
  return path;
}

TaskLifecycle::TaskLifecycle(const Model& model)
    : frames_(static_cast<int>(std::lround(model.paper.tau_max_task / model.paper.dt))) {}

bool TaskLifecycle::active(const Task& task, std::uint32_t frame) const {
  return task.kind != TaskKind::Null && frame >= task.start_frame &&
         frame < task.start_frame + static_cast<std::uint32_t>(frames_);
}

FighterTasks TaskLifecycle::activeAt(const FighterTasks& tasks, std::uint32_t frame) const {
  FighterTasks out = tasks;
  for (Task& t : out)
    if (!active(t, frame)) t = Task{};
  return out;
}

bool TaskLifecycle::landed(const Task& task, const HandState& hand) {
  return task.kind == TaskKind::Punch && hand.last_hit_frame >= static_cast<std::int32_t>(task.start_frame) &&
         hand.last_hit_target == task.target;
}

bool TaskLifecycle::blocked(const Task& task, const HandState& hand) {
  return task.kind == TaskKind::Punch && hand.last_blocked_frame >= static_cast<std::int32_t>(task.start_frame);
}

bool TaskLifecycle::ended(const Task& task, const HandState& hand, std::uint32_t frame) const {
  // A task stamped for a later frame (network play: the next frame to plan) has not begun,
  // so it has not ended either.
  return task.kind != TaskKind::Null &&
         (landed(task, hand) || blocked(task, hand) || frame >= task.start_frame + static_cast<std::uint32_t>(frames_));
}

void TaskLifecycle::expire(FighterTasks& tasks, const FighterState& fighter, std::uint32_t frame) const {
  for (std::size_t h = 0; h < 2; ++h)
    if (ended(tasks[h], fighter.hands[h], frame)) tasks[h] = Task{};
}

}  // namespace kumite
