#pragma once
// The pure bookkeeping of lockstep play (DESIGN.md, "Lockstep over ENet"): which frames of
// each fighter's action stream are known, what the opponent has not acknowledged yet, the
// round-trip estimate, the input delay that follows it, and the host's game-speed schedule.
// Nothing here touches the network, a clock or a thread, so every rule is unit-tested.

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "net/wire.h"

namespace kumite::net {

/// Frames before the first planned action: both peers hold the start state's action for
/// frames 0 .. delay-1 without sending it (the handshake's input delay decides how many).
struct Prefill {
  std::uint32_t frames = 0;  ///< how many leading frames are assumed, not sent
  Action action;             ///< what each of them holds
};

/// One fighter's action stream as this peer knows it: every frame below next() is known;
/// frames arrive in order (the sender repeats everything not yet acknowledged), so a gap
/// is never stored.
class ActionStream {
 public:
  /// A stream whose first `prefill.frames` frames hold `prefill.action`.
  explicit ActionStream(const Prefill& prefill);

  /// The outcome of add().
  enum class Added : std::uint8_t {
    New,        ///< the next frame: appended
    Duplicate,  ///< already known with the same action: ignored
    Conflict,   ///< already known with another action: the sender broke the protocol
    Gap,        ///< beyond next(): ignored (an older frame is still missing)
  };
  /// Adds one frame's action; keeps the newest FrameAction's predictions and tasks.
  Added add(const FrameAction& frame);
  /// The first frame not known yet.
  std::uint32_t next() const { return static_cast<std::uint32_t>(actions_.size()); }
  /// True when `frame` is known.
  bool has(std::uint32_t frame) const { return frame < next(); }
  /// The action of a known frame.
  const Action& at(std::uint32_t frame) const { return actions_.at(frame); }
  /// The HUD bytes sent with a known frame (all zero for the prefill).
  const std::array<std::uint8_t, kHudBytes>& hudAt(std::uint32_t frame) const { return huds_.at(frame); }
  /// Every known action, frame 0 first.
  const std::vector<Action>& all() const { return actions_; }
  /// The newest sent FrameAction (its predictions and tasks), if any frame was added.
  const std::optional<FrameAction>& newest() const { return newest_; }
  /// What is known from frame `from` on (what the planning thread needs of the opponent).
  struct View;
  View view(std::uint32_t from) const;

 private:
  std::vector<Action> actions_;
  std::vector<std::array<std::uint8_t, kHudBytes>> huds_;
  std::optional<FrameAction> newest_;
};

/// A slice of an ActionStream from frame `first` on, with the newest predictions.
struct ActionStream::View {
  std::uint32_t first = 0;
  std::vector<Action> known;          ///< actions of frames first, first + 1, ...
  std::optional<FrameAction> newest;  ///< the stream's newest FrameAction
  Action held;                        ///< the last known action (held when nothing else is known)

  /// The action the stream's owner is expected to do at `frame` (at least `first`): the
  /// known one, else the newest frame's predictions, then its last prediction (or action) held.
  Action guess(std::uint32_t frame) const;
};

/// This peer's own frames the opponent has not acknowledged, and the Actions packets that
/// repeat them (Gaffer on Games: every unacknowledged action in every packet).
class OutQueue {
 public:
  /// Frames below `first` are assumed by both sides (the prefill) and never sent.
  explicit OutQueue(std::uint32_t first) : acked_next_(first) {}
  /// Queues the next own frame (frames must be queued in order).
  void push(FrameAction frame);
  /// The opponent has every frame up to `frame`; stale and future acks are ignored.
  void ack(std::uint32_t frame);
  /// Frames waiting for an ack.
  std::size_t size() const { return pending_.size(); }
  /// The first frame not acknowledged yet.
  std::uint32_t firstUnacked() const { return acked_next_; }
  /// The packet to send now: the oldest unacknowledged frames, as many as fit in
  /// `max_bytes`; only the newest frame in it carries predictions, and only when it is the
  /// newest queued. Empty when nothing is waiting.
  std::optional<Actions> packet(std::size_t max_bytes) const;

 private:
  std::deque<FrameAction> pending_;
  std::uint32_t acked_next_;
};

/// Encoded size of an Actions message holding `frames` frames, `predicted` predictions in all.
std::size_t actionsBytes(std::size_t frames, std::size_t predicted);

/// Smoothed round-trip time from Ping/Pong samples (TCP's estimator: gain 1/8 for the mean,
/// 1/4 for the mean deviation).
///
/// Samples that measured a stall, not the path, are left out of the estimate: after a peer
/// was stopped (a frozen process, a debugger) it answers every Ping that queued up at once,
/// and those Pongs arrive together although their Pings left a Ping interval apart. Their
/// round trips (3 s, 2.75 s, ... after a 3 s stop) said nothing about the path, yet they
/// held the input delay at its maximum for the rest of a match. A sample is such an echo
/// when it arrives less than half its send spacing after the previous one (send time =
/// arrival − round trip). The first Pong after a stall is not an echo, but it is far above
/// the estimate: such a sample waits for the next one, and is taken only if that one
/// confirms it (a lasting change of the path; at least half as long). Values left out still
/// count for max().
class RttEstimator {
 public:
  /// Adds one measured round trip, ms (no arrival time: every sample is taken).
  void add(double sample_ms);
  /// Adds one measured round trip, ms, that arrived at `arrival_ms` (any steady clock, ms).
  void add(double sample_ms, double arrival_ms);
  /// Samples left out as echoes of a stall.
  int stale() const { return stale_; }
  /// Samples so far.
  int count() const { return count_; }
  /// Smoothed round trip, ms (0 before the first sample).
  double smoothed() const { return smoothed_; }
  /// Smoothed mean deviation, ms.
  double deviation() const { return deviation_; }
  /// Mean of all samples, ms.
  double mean() const { return count_ ? sum_ / count_ : 0.0; }
  /// Smallest sample, ms.
  double min() const { return min_; }
  /// Largest sample, ms.
  double max() const { return max_; }

 private:
  int count_ = 0, stale_ = 0;
  double smoothed_ = 0, deviation_ = 0, sum_ = 0, min_ = 0, max_ = 0;
  std::optional<double> last_arrival_ms_, last_sent_ms_, pending_ms_;
};

/// The figures the input delay has to cover.
struct DelayNeeds {
  double rtt_ms = 0;       ///< smoothed round trip
  double rtt_dev_ms = 0;   ///< its mean deviation (jitter)
  double plan_ms = 0;      ///< smoothed planning time of one frame
  double frame_ms = 33.3;  ///< wall time of one frame at the game speed (dt / speed)
};

/// Frames of input delay that cover `needs`: an action planned at frame f for frame f + D
/// must be planned (plan_ms), cross to the opponent and its acknowledgements come back
/// (rtt + 2 deviations: the opponent's clock trails ours by half a round trip), plus one
/// frame for a lost packet's repeat in the next packet. At least 1, at most kMaxInputDelay.
int neededDelay(const DelayNeeds& needs);

/// The input delay in use: rises one frame per stepped frame towards what is needed (so the
/// planner is never asked for several frames at once); falls once a lower figure held for
/// `fall_after_s` (jitter must not make it oscillate), then straight to the highest figure
/// needed in that period, not one frame per period (after a 3 s stall it was at 30 frames,
/// and one frame per 3 s took the rest of the match to come back). Fixed when set by hand.
class InputDelay {
 public:
  /// Starts at `initial` frames; `fixed` keeps it there whatever is measured.
  InputDelay(int initial, bool fixed, double fall_after_s = 1.0);
  /// Called once per stepped frame with the delay now needed and the wall time, s.
  void update(int needed, double now_s);
  /// Frames of delay.
  int frames() const { return frames_; }
  /// Smallest and largest value so far.
  int min() const { return min_; }
  int max() const { return max_; }

 private:
  int frames_, min_, max_;
  bool fixed_;
  double fall_after_s_;
  std::optional<double> lower_since_;
  int lower_peak_ = 0;  // the highest figure needed since lower_since_
};

/// Game speed and pause, as the host announced them frame by frame (Control messages):
/// both peers apply a change on the announced frame.
class ControlSchedule {
 public:
  /// Speed and pause in force from frame 0.
  ControlSchedule(float speed, bool paused);
  /// Adds an announcement; a later one for the same or an earlier frame wins from its frame on.
  void add(const Control& control);
  /// What is in force at `frame`.
  Control at(std::uint32_t frame) const;
  /// The newest announcement.
  const Control& latest() const { return entries_.back(); }

 private:
  std::vector<Control> entries_;  // by frame, increasing
};

}  // namespace kumite::net
