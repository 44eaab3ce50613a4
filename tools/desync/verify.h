#pragma once
// The harness's verdict on a match record. The re-simulation itself is the replay verifier's
// (game/replay_verify.h: every frame stepped again, every recorded hash, snapshot and the end
// checked, a disagreement repaired from the next snapshot); this adds the one rule the
// harness needs on top: a record verifies when each disagreement the re-simulation finds is a
// desync the players logged themselves (a drift injected on a peer, or a drifting build, puts
// that peer's own states in its record), and the end is reached exactly.

#include <cstdint>
#include <optional>
#include <string>

#include "game/record_file.h"
#include "game/replay_verify.h"
#include "kumite/sim/model.h"

namespace kumite::desync {

/// What verifying a record found.
struct RecordVerdict {
  VerifyReport report;  ///< the re-simulation's findings
  bool passed = false;
  std::string summary;                             ///< one line for a person
  int desyncs_recorded = 0;                        ///< Desync entries in the record
  int explained = 0;                               ///< disagreements at a desync the players logged
  std::optional<std::uint32_t> first_unexplained;  ///< the first disagreement no logged desync explains
};

/// Verifies `record` against `model` (the record's model hash must match it).
RecordVerdict verifyMatchRecord(const Record& record, const Model& model, const VerifyProgress& progress = {});

}  // namespace kumite::desync
