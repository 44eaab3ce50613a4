#pragma once
// The folder where the window keeps the player's last matches without being asked:
// $XDG_DATA_HOME/kumite/replays, or ~/.local/share/kumite/replays when XDG_DATA_HOME is unset
// or not absolute (the XDG base directory rule). Each match is one file named by its start
// time and the two names; once more than the limit are there, the oldest go.

#include <cstddef>
#include <ctime>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "game/record_file.h"

namespace kumite {

/// Matches kept in the folder.
inline constexpr std::size_t kKeptReplays = 20;

/// The replays folder for this user from the environment; nullopt when neither
/// XDG_DATA_HOME nor HOME says where the user's data goes.
std::optional<std::filesystem::path> replayFolder();

/// The file name for a match that started at `when` between `names`, e.g.
/// "20261215-134502-alice-vs-AI-level-2.kmr" (characters outside [A-Za-z0-9_.-] become '-').
std::string replayFileName(std::time_t when, const std::array<std::string, 2>& names);

/// Saves `record` into `folder` (created if missing) as replayFileName(when, ...), then
/// removes the oldest records beyond `keep` (only files this function names: *.kmr).
/// Returns the path written. Throws std::runtime_error naming the path on failure.
std::filesystem::path saveToReplayFolder(const std::filesystem::path& folder, const Record& record, std::time_t when,
                                         std::size_t keep = kKeptReplays);

/// The records in `folder`, newest first.
std::vector<std::filesystem::path> listReplays(const std::filesystem::path& folder);

}  // namespace kumite
