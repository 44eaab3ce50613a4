#pragma once
// The window of `kumite replay FILE`: the game window showing a ReplaySession, with the
// replay mode's timeline bar, seek keys and free camera.

#include <memory>
#include <string>
#include <vector>

#include "kumite/game/replay_session.h"

namespace kumite::client {

/// Plays `timeline` (indexed for `model`) in a window until it closes. `window_args` are the
/// window's own options (--size, --palette, --script, --frames, --screenshot, ...). Returns
/// 0, 1 when a screenshot could not be written, or 4 without a display; throws
/// UsageError for a bad option.
int runReplayWindow(const std::vector<std::string>& window_args, const Model& model,
                    const std::shared_ptr<const ReplayTimeline>& timeline, const ReplaySessionConfig& config);

}  // namespace kumite::client
