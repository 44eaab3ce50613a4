#include "scripted_player.h"

#include <stdexcept>

#include "kumite/control/costs.h"

namespace kumite::bench {
namespace {

// Click k: hands in turn, and head twice, then chest twice.
void punchClick(Session& session, std::uint32_t k) {
  session.setTask(static_cast<int>(k % 2), Task::punch((k / 2) % 2 ? HitTarget::Chest : HitTarget::Head));
}

}  // namespace

const std::vector<std::string>& scriptedPlayers() {
  static const std::vector<std::string> kNames = {"spam", "steady", "turtle", "idle"};
  return kNames;
}

void scriptedClicks(const std::string& name, Session& session, const World& world) {
  const std::uint32_t frame = session.current().frame;
  if (name == "idle") return;
  if (name == "spam" || name == "steady") {
    const std::uint32_t every = name == "spam" ? 12 : 30;
    if (frame % every == 0) punchClick(session, frame / every);
    return;
  }
  if (name != "turtle") throw std::invalid_argument("unknown scripted player '" + name + "'");
  const int me = session.localFighter();
  const Model& m = session.model();
  const std::uint32_t k = frame / 60;
  const int puncher = frame % 60 == 0 ? static_cast<int>(k % 2) : -1;
  if (puncher >= 0) punchClick(session, k);
  if (frame % 15 != 0) return;
  // A cover: each free hand 20 cm out from its head towards the opponent's shoulder on that
  // side (the line a straight punch from that shoulder takes).
  const Eigen::Vector3d head = punchPoint(world, me, HitTarget::Head);
  const std::array<FighterTasks, 2> tasks = session.tasks();
  for (int h = 0; h < 2; ++h) {
    const Task& t = tasks[static_cast<std::size_t>(me)][static_cast<std::size_t>(h)];
    if (h == puncher || (t.kind == TaskKind::Punch && frame < t.start_frame + 15)) continue;
    const int their_hand = m.hand[static_cast<std::size_t>(1 - h)];
    const int shoulder = m.bones[static_cast<std::size_t>(m.bones[static_cast<std::size_t>(their_hand)].parent)].parent;
    session.setTask(h, Task::move(head + 0.2 * (world.bonePose(1 - me, shoulder).position - head).normalized()));
  }
}

}  // namespace kumite::bench
