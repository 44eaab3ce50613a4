#include "kumite/control/screen.h"

#include "kumite/control/costs.h"

namespace kumite {

Screen Screen::of(const World& world) {
  const Model& m = world.model();
  Screen s;
  s.frame = world.frame();
  const MatchState state = world.save();  // the hit bookkeeping the HUD shows
  for (int f = 0; f < 2; ++f) {
    SeenFighter& v = s.fighters[static_cast<std::size_t>(f)];
    for (std::size_t b = 0; b < m.bones.size(); ++b) {
      const int bone = static_cast<int>(b);
      v.pivot.push_back(world.bonePose(f, bone).position);
      v.center.push_back(world.boneCenter(f, bone));
      v.velocity.push_back(world.boneVelocity(f, bone).linear);
    }
    for (int h = 0; h < 2; ++h) {
      v.hand[static_cast<std::size_t>(h)] = world.handPosition(f, h);
      v.hand_velocity[static_cast<std::size_t>(h)] = world.boneVelocity(f, m.hand[static_cast<std::size_t>(h)]).linear;
    }
    for (int h = 0; h < 2; ++h)
      v.last_hit_frame[static_cast<std::size_t>(h)] =
          state.fighters[static_cast<std::size_t>(f)].hands[static_cast<std::size_t>(h)].last_hit_frame;
    v.head = punchPoint(world, f, HitTarget::Head);
    v.chest = punchPoint(world, f, HitTarget::Chest);
  }
  return s;
}

}  // namespace kumite
