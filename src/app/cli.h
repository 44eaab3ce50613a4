#pragma once
// Plumbing for Kumite's programs: progress lines, JSON output, files; and the parsing they
// share with the window (kumite/command_line.h) under the names the programs use.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "kumite/command_line.h"

namespace kumite::app {

using kumite::addDataOption;
using kumite::loadModelFrom;
using kumite::nearestWord;
using kumite::parseArgs;
using kumite::UsageError;

/// Prints "label: done/total (pct) ETA" to stderr at most a few times a second.
class Progress {
 public:
  /// `enabled` false makes every call a no-op.
  Progress(std::string label, std::uint64_t total, bool enabled);
  /// Reports `done` units.
  void update(std::uint64_t done);
  /// Ends the line.
  void finish();

 private:
  std::string label_;
  std::uint64_t total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
};

/// True when stderr is a terminal (progress is shown by default then).
bool stderrIsTerminal();

/// Writes `text` to `path`; throws std::runtime_error with the path on failure.
void writeFile(const std::filesystem::path& path, const std::string& text);

/// Writes the nlohmann::json (or ordered_json) `j` to `path`, indented, with a final newline;
/// bytes that are not UTF-8 are replaced rather than thrown on. Throws like writeFile.
template <class Json>
void writeJson(const std::filesystem::path& path, const Json& j) {
  writeFile(path, j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n");
}

}  // namespace kumite::app
