#pragma once
// What `kumite-desync match` saw of a run: both peers' status samples, their desync events,
// the faults as carried out, how each process ended. The checks (match_checks.cpp), the
// timeline picture (timeline_svg.cpp) and the JSON report all read this one record.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "faults.h"
#include "kumite/sim/model.h"

namespace kumite::desync {

/// One status line of a peer ("status frame=... rtt_ms=... delay=... waiting=... stalls=... desyncs=...").
struct StatusSample {
  double t = 0;  ///< s since the match started
  std::uint32_t frame = 0;
  double rtt_ms = 0;
  int delay = 0;
  bool waiting = false;
  int stalls = 0;
  int desyncs = 0;
};

/// A desync a peer reported, and its repair.
struct DesyncEvent {
  PeerRole peer = PeerRole::Host;
  std::uint32_t frame = 0;              ///< the desynced frame (the hash check's)
  double t = 0;                         ///< when it was detected, s
  std::optional<double> corrected_t;    ///< when that peer logged it corrected, s
  std::optional<double> correction_ms;  ///< the peer's own figure
  std::string text;
};

/// A fault as the harness carried it out.
struct FaultEvent {
  std::string what;               ///< "freeze join", "blackout", "kill join"
  double start_t = 0, end_t = 0;  ///< s since the match started (kill: end = start)
  bool done = false;              ///< it was carried out (the match may end before its time)
};

/// One peer's end.
struct PeerEnd {
  std::optional<int> exit_code;
  std::optional<std::uint32_t> final_frame;
  std::string final_hash;
  std::string final_line;
  std::string record_path, json_path;
  std::optional<double> ended_t;  ///< when the process exited, s since the match started
  std::optional<double> lost_t;   ///< when it logged that the opponent stopped answering
  std::string last_stderr;        ///< the last lines it wrote, for a failure report
};

/// Everything collected.
struct MatchRun {
  FaultScript script;
  std::uint32_t frames = 0;
  std::uint32_t hash_interval = 30;
  std::uint64_t seed = 1;
  bool no_snapshots = false;
  double stall_bound_ms = 1500;
  double timeout_ms = 5000;
  std::array<std::string, 2> binaries;
  std::array<std::vector<StatusSample>, 2> status;
  std::vector<DesyncEvent> desyncs;
  std::vector<FaultEvent> faults;
  std::array<PeerEnd, 2> ends;
  double match_seconds = 0;  ///< from the match start to the last peer's exit
  bool started = false;      ///< the match started (both peers past the handshake)
  std::string dump_dir;      ///< where the peers wrote their desync dumps
};

/// One check of the run: what must hold, whether it did, and the figure that says so.
struct CheckResult {
  std::string name;
  bool passed = false;
  std::string figure;
};

/// The figures of a cross-build (or any drifting) run.
struct DriftReport {
  int hash_checks = 0;                             ///< checks that could have found a desync
  int desyncs = 0;                                 ///< desyncs found
  std::vector<double> position_mm, velocity_mm_s;  ///< drift at each detection (from the dumps)
  std::vector<double> correction_ms;               ///< each desync's correction latency
};

/// The checks of `run`, in report order.
std::vector<CheckResult> checkRun(const MatchRun& run, const Model& model);

/// The drift figures of `run` (reads the peers' dumps for the drift sizes).
DriftReport driftReport(const MatchRun& run, const Model& model);

/// The p-th percentile (0-100) of `v` (nearest rank); 0 for an empty list.
double percentile(std::vector<double> v, double p);

/// The run's timeline as an SVG picture: round trip, input delay, stalls, desyncs found and
/// corrected, faults active; one row per quantity over match time, both peers.
std::string timelineSvg(const MatchRun& run);

}  // namespace kumite::desync
