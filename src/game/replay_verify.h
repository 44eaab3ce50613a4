#pragma once
// Re-simulation of a match record or stream: every recorded frame stepped again on a fresh
// World, every Hash entry, snapshot and the End checked against the state this program
// computes. `kumite replay FILE --headless` prints its report; `kumite-desync verify` calls
// it too. A disagreement is repaired from the next snapshot (as a spectator would be), so
// one report lists each separate disagreement, the first one first.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "game/record_file.h"
#include "kumite/sim/match_state.h"
#include "kumite/sim/model.h"

namespace kumite {

/// What a re-simulation found.
struct VerifyReport {
  /// One place where the record and this program disagree.
  struct Disagreement {
    std::uint32_t frame = 0;
    std::string text;  ///< what differed: the hashes, or the fields of a snapshot
  };

  std::uint32_t first_frame = 0;                   ///< the state it started from
  std::uint32_t frames = 0;                        ///< frames stepped
  int hashes_checked = 0;                          ///< Hash entries compared
  std::vector<Disagreement> disagreements;         ///< in frame order (at most kMaxListed)
  int disagreement_count = 0;                      ///< all of them
  std::vector<std::uint32_t> disagreement_frames;  ///< the frame of each one, listed or not
  std::vector<std::string> recorded_desyncs;       ///< the desyncs the players themselves logged
  std::optional<StreamEnd> end;                    ///< the record's End, if any
  bool end_matches = false;                        ///< the final state is the End's frame and hash
  MatchState final_state;                          ///< the last state stepped
  std::string error;                               ///< why the stream could not be followed (empty: it could)

  /// Disagreements listed in full; the rest are counted.
  static constexpr std::size_t kMaxListed = 20;
  /// No disagreement, the whole stream followed, and the end (if recorded) reached exactly.
  bool ok() const { return error.empty() && disagreement_count == 0 && (!end || end_matches); }
};

/// Reports progress: frames done of about `total`.
using VerifyProgress = std::function<void(std::uint32_t done, std::uint32_t total)>;

/// Re-simulates `entries` (a stream: the Header first) for `model`.
VerifyReport verifyStream(const Model& model, std::span<const StreamEntry> entries, const VerifyProgress& progress = {});
/// Re-simulates a record (the same, after checking its model hash).
VerifyReport verifyRecord(const Model& model, const Record& record, const VerifyProgress& progress = {});

/// The report for a person: one line per finding, the verdict last.
std::string verifyText(const VerifyReport& report, const Model& model);
/// The report as a JSON object (keys in the order written).
nlohmann::ordered_json verifyJson(const VerifyReport& report, const Model& model);

}  // namespace kumite
