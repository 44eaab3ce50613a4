#include "kumite/control/ai_duck.h"

#include <algorithm>

#include "kumite/control/ai.h"
#include "kumite/sim/scenario.h"

namespace kumite {
namespace {

// Frames it stays down after the fist was last seen coming: a punch that missed is pulled
// back through the same space.
constexpr std::int64_t kStayDownFrames = 6;
// Below standing by more than this, m, it rises.
constexpr double kStandingSlack = 0.005;

}  // namespace

AiDuck::AiDuck(const Model& model, int level, std::uint64_t seed)
    : model_(model),
      chance_(model.ai[static_cast<std::size_t>(std::clamp(level, 1, 3) - 1)].duck_chance),
      seed_(mix64(seed ^ 0xd0c4ull)),
      standing_z_(model.bones[static_cast<std::size_t>(model.pelvis)].pivot.z() +
                  model.bones[static_cast<std::size_t>(model.pelvis)].com().z()) {}

void AiDuck::decide(const SeenFighter& seen, const SeenFighter& own, std::uint32_t seen_frame, std::uint32_t frame,
                    double ahead_s) {
  // A jump in frames (a new match, a loaded snapshot) starts afresh.
  if (last_frame_ >= 0 && last_frame_ + 1 != static_cast<std::int64_t>(frame)) {
    last_incoming_ = {-100, -100};
    ducking_ = {};
    down_until_ = -1;
  }
  last_frame_ = frame;
  for (int h = 0; h < 2; ++h) {
    const SeenThreat threat = readThreat(seen, h, own, ahead_s);
    if (!threat.incoming || threat.target != HitTarget::Head) continue;
    const auto uh = static_cast<std::size_t>(h);
    if (static_cast<std::int64_t>(seen_frame) > last_incoming_[uh] + kNewPunchFrames) {
      ducking_[uh] = chance_ > 0 && unitOfHash(mix64(seed_ ^ mix64(seen_frame * 0x9e37ull + 71 + uh))) < chance_;
      ++seen_count_;
      duck_count_ += ducking_[uh];
    }
    last_incoming_[uh] = seen_frame;
    if (ducking_[uh]) down_until_ = static_cast<std::int64_t>(frame) + kStayDownFrames;
  }
  const auto pelvis = static_cast<std::size_t>(model_.pelvis);
  if (static_cast<std::int64_t>(frame) <= down_until_)
    command_ = -1.0;
  else
    command_ = own.center[pelvis].z() < standing_z_ - kStandingSlack ? 1.0 : 0.0;
}

}  // namespace kumite
