#pragma once
// The fault script of `kumite-desync match`: what the network path does for the whole run
// (through kumite-netcond) and the faults the harness carries out at chosen times or frames.
// A script is text, one statement per line ('#' starts a comment):
//
//   frames 900                       how many frames the match runs (a --frames option wins)
//   seed 7                           seed of the match and of the conditioner's decisions
//   net latency=150 jitter=40 loss=0.1 duplicate=0.01 reorder=0.02   the path (ms, probabilities)
//   blackout at=8 for=2              every datagram dropped both ways from 8 s for 2 s
//   freeze join at=5 for=3           the joiner stopped (SIGSTOP) from 5 s for 3 s (then SIGCONT)
//   kill join at=6                   the joiner killed (SIGKILL) at 6 s
//   perturb host field=f0.rail.vel eps=1e-6 frame=300          one drift on the host, after frame 300
//   perturb join field=f1.torso.vel.x eps=1e-6 every=300 from=150   one every 300 frames from 150
//   expect-desyncs                   desyncs are expected without perturbations (a cross-build run)
//
// Times are seconds after the match started (the host's "match started" line). Named presets
// (presetScript) are scripts in this same language: one catalogue for the tests, CI and users.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace kumite::desync {

/// Which peer a fault acts on.
enum class PeerRole { Host = 0, Join = 1 };

/// "host" or "join".
const char* roleName(PeerRole r);

/// A fault carried out at a time.
struct TimedFault {
  enum class Kind { Blackout, Freeze, Kill } kind = Kind::Blackout;
  PeerRole peer = PeerRole::Join;  ///< Freeze and Kill
  double at_s = 0;
  double for_s = 0;  ///< Blackout and Freeze
};

/// Drift injected on one peer at frames.
struct PerturbFault {
  PeerRole peer = PeerRole::Host;
  std::string field;  ///< a state field key (kumite-desync fields)
  double eps = 1e-6;
  std::uint32_t frame = 0;  ///< the first (or only) frame
  std::uint32_t every = 0;  ///< 0: once; else again every this many frames
};

/// The path between the peers, for the whole run.
struct NetFaults {
  double latency_ms = 0, jitter_ms = 0, loss = 0, duplicate = 0, reorder = 0;
  /// True when nothing is set (the peers may then talk directly, without the conditioner).
  bool clean() const { return latency_ms == 0 && jitter_ms == 0 && loss == 0 && duplicate == 0 && reorder == 0; }
};

/// A whole fault script.
struct FaultScript {
  std::string name;  ///< the preset's name or the file's path
  std::optional<std::uint32_t> frames;
  std::optional<std::uint64_t> seed;
  NetFaults net;
  std::vector<TimedFault> timed;
  std::vector<PerturbFault> perturbs;
  bool expect_desyncs = false;
  /// Frames of every perturbation of `peer` up to `last`, in order.
  std::vector<std::uint32_t> perturbFrames(PeerRole peer, std::uint32_t last) const;
  /// True when a peer is killed.
  bool kills() const;
  /// True when `peer` is killed.
  bool kills(PeerRole peer) const;
};

/// Parses a script; `name` is used in messages. Throws std::invalid_argument naming the line.
FaultScript parseFaultScript(const std::string& text, const std::string& name);

/// The named presets, in catalogue order.
const std::vector<std::string>& presetNames();
/// The text of preset `name` (empty if unknown). Each begins with a comment saying what it proves.
std::string presetScript(const std::string& name);

}  // namespace kumite::desync
