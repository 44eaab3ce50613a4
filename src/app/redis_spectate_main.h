#pragma once
// `kumite spectate redis://HOST[:PORT]/MATCH`: watch a match from a Redis stream.

#include <string>
#include <vector>

#include "kumite/command_line.h"

namespace kumite::app {

/// True when `args` (starting with "spectate") name a redis:// stream to watch.
bool isRedisSpectate(const std::vector<std::string>& args);

/// Runs `kumite spectate redis://...` with `args` (starting with "spectate"); returns how it
/// ended, with the exit code (0 watched to the end or to --frames, 5 the stream is not a match or never came,
/// 6 the stream was lost before the end, 130 interrupted).
ModeEnd runRedisSpectate(const std::vector<std::string>& args);

}  // namespace kumite::app
