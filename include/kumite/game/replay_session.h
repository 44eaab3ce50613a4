#pragma once
// The replay backend of Session (GGPO's backends behind one interface): a match record
// played back. Nothing is planned and no command changes the match; the player pauses,
// changes the speed (0.12x to 4x) and seeks. Seeking starts from the nearest keyframe
// snapshot, so it costs at most a few seconds of game time in steps.

#include <chrono>
#include <cstdint>
#include <memory>

#include "kumite/game/session.h"

namespace kumite {

class ReplayTimeline;
class ReplayPlayer;

/// How a replay starts.
struct ReplaySessionConfig {
  double speed = 1.0;  ///< playback speed, fraction of real time (0.12 to 4)
  bool paused = false;
  int viewpoint = -1;             ///< the fighter whose side the window shows (-1: the recorder's, else 0)
  std::int64_t start_frame = -1;  ///< the frame to start at (-1: the record's first)
};

/// A match record, played back.
class ReplaySession final : public Session {
 public:
  /// Slowest and fastest playback speeds.
  static constexpr double kMinSpeed = 0.12, kMaxSpeed = 4.0;

  /// Plays `timeline` (a record indexed for `model`; both must outlive the session).
  ReplaySession(const Model& model, const std::shared_ptr<const ReplayTimeline>& timeline,
                const ReplaySessionConfig& config = {});
  ~ReplaySession() override;

  void update(double wall_seconds) override;
  std::vector<SessionEvent> pollEvents() override;
  const Model& model() const override;
  const MatchState& current() const override;
  const MatchState& previous() const override;
  double blend() const override;
  int localFighter() const override;
  std::array<FighterTasks, 2> tasks() const override;
  SessionStatus status() const override;
  /// Ignored: a replay takes no commands.
  void setTask(int hand, const Task& task) override;
  /// Ignored.
  void setRail(double fraction) override;
  void setCrouch(double fraction) override;
  void setPaused(bool paused) override;
  bool paused() const override;
  /// Sets the playback speed, clamped to kMinSpeed..kMaxSpeed.
  void setGameSpeed(double speed) override;
  double gameSpeed() const override;
  /// Back to the first frame.
  void restart() override;

  /// Moves to `frame` (clamped to the record's frames).
  void seek(std::int64_t frame);
  /// The record's first and last frames.
  std::uint32_t firstFrame() const;
  /// The state after the last recorded frame.
  std::uint32_t lastFrame() const;
  /// Wall time the last seek took, ms.
  double lastSeekMs() const { return last_seek_ms_; }
  /// Shows the match from fighter `f`'s side (0 or 1).
  void setViewpoint(int f);
  /// The players' game speed at the frame shown.
  double recordedSpeed() const;
  /// The record's index.
  const ReplayTimeline& timeline() const;

 private:
  const Model& model_;
  std::unique_ptr<ReplayPlayer> player_;
  std::vector<SessionEvent> events_;
  double speed_, accum_ = 0, last_seek_ms_ = 0;
  bool paused_;
  int viewpoint_;
};

}  // namespace kumite
