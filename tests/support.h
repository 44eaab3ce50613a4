#pragma once
// Helpers shared by the tests: the built-in model, scratch folders, data-file edits.

#include <filesystem>
#include <string>

#include "kumite/sim/model.h"

namespace kumite::test {

/// The built-in model, loaded once per test binary.
const Model& builtinModel();

/// A fresh private folder under the system temp dir, removed when destroyed; unique per
/// process and call, so tests running in parallel never share one.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  /// The folder.
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Copies the built-in data folder into `dir`.
void copyBuiltinData(const std::filesystem::path& dir);
/// Replaces the first occurrence of `from` with `to` in `file`; fails the test if absent.
void replaceInFile(const std::filesystem::path& file, const std::string& from, const std::string& to);
/// Loads a copy of the built-in data with `from` replaced by `to` in `file` (e.g.
/// "character.kv"); returns the DataError's message, or "" when it loads.
std::string loadErrorWithEdit(const std::string& file, const std::string& from, const std::string& to);
/// Reads a whole file.
std::string readFile(const std::filesystem::path& file);

}  // namespace kumite::test
