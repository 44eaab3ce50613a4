#include "kumite/control/sparring.h"

#include <algorithm>

namespace kumite {

const char* sparringName(SparringKind kind) {
  switch (kind) {
    case SparringKind::Guard: return "guard";
    case SparringKind::Block: return "block";
    case SparringKind::Punch: return "punch";
  }
  return "?";
}

std::optional<SparringKind> sparringKindOf(const std::string& name) {
  for (SparringKind k : {SparringKind::Guard, SparringKind::Block, SparringKind::Punch})
    if (name == sparringName(k)) return k;
  return std::nullopt;
}

SparringCommander::SparringCommander(const Model& model, int fighter, SparringOptions options, std::uint64_t seed)
    : ai_(model, fighter, 3, seed), options_(options) {
  options_.punch_interval = std::max(1, options_.punch_interval);
  // The first punch after a short wait, so the player sees the partner stand first.
  next_punch_ = static_cast<std::uint32_t>(std::min(options_.punch_interval, 30));
}

void SparringCommander::decide(const World& world, FighterTasks& tasks, double& rail) {
  // The AI commander decides as it would; what the partner does not do is taken back out.
  const FighterTasks before = tasks;
  ai_.decide(world, tasks, rail);  // from the screen alone, as the AI commander
  const std::uint32_t frame = world.frame();
  switch (options_.kind) {
    case SparringKind::Guard:  // no task ever given, no step taken: the default guard, a target to punch
      tasks = before;
      rail = 0.0;
      break;
    case SparringKind::Block:
      for (std::size_t h = 0; h < 2; ++h)
        if (tasks[h].kind == TaskKind::Punch &&
            !(before[h].kind == TaskKind::Punch && before[h].start_frame == tasks[h].start_frame))
          tasks[h] = before[h];  // a new punch: not given
      break;
    case SparringKind::Punch: {
      tasks = before;
      if (frame < next_punch_) break;
      // Alternate hands, and head and chest every second punch: left head, right head, left chest, right chest.
      const std::size_t hand = static_cast<std::size_t>(punches_ % 2);
      tasks[hand] = Task::punch((punches_ / 2) % 2 == 0 ? HitTarget::Head : HitTarget::Chest, frame);
      ++punches_;
      next_punch_ = frame + static_cast<std::uint32_t>(options_.punch_interval);
      break;
    }
  }
}

}  // namespace kumite
