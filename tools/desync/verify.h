#pragma once
// Verifying a match record: re-simulate its actions from frame 0 and compare with every
// recorded hash check, the desyncs it recorded and its final hash; say where it first
// disagrees. The host's state is the canonical one, so each check is compared with the
// host's hash of it (the record's own hash in the host's record, the opponent's in the
// joiner's). A disagreement at a frame the record logged as a desync is explained: the host's
// state left the actions' trajectory there (an injected drift or a drifting build on the
// host), and a record without the host's snapshot cannot be followed further.

#include <cstdint>
#include <optional>
#include <string>

#include "game/match_record.h"
#include "kumite/sim/model.h"

namespace kumite::desync {

/// What verifying a record found.
struct RecordVerdict {
  bool passed = false;
  std::string summary;                  ///< one line for a person
  std::uint32_t frames = 0;             ///< frames re-simulated
  int checks = 0, checks_verified = 0;  ///< recorded hash checks, and those that agree
  std::optional<std::uint32_t> first_disagreement;  ///< frame
  bool explained = false;               ///< the first disagreement is a recorded desync
  bool final_verified = false;          ///< the final hash agrees with the re-simulation
  int desyncs_recorded = 0;
};

/// Verifies `r` against `model` (the record's model hash must match it).
RecordVerdict verifyRecord(const MatchRecord& r, const Model& model);

}  // namespace kumite::desync
