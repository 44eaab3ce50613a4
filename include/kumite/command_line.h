#pragma once
// Command-line parsing that every Kumite program and the window share: option errors,
// strict parsing (unknown options and stray words are refused), typo hints and --data.
// The programs' own helpers (progress lines, JSON, files) are in src/app/cli.h.

#include <boost/program_options.hpp>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "kumite/sim/model.h"

namespace kumite {

/// A problem with the command line: printed with a hint to --help, exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How a mode ended, for the dispatcher that started it (`kumite`'s main, or its main menu).
struct ModeEnd {
  ModeEnd() = default;
  /// A mode that ended with exit code `exit_code` and asks for nothing more.
  explicit ModeEnd(int exit_code) : code(exit_code) {}

  int code = 0;  ///< the exit code
  /// Set when the player chose Menu on a window's match summary: the window's own options
  /// (--size, --palette, --script, ...), which the main menu opens with.
  std::optional<std::vector<std::string>> menu;
  std::uint32_t script_next = 0;  ///< with --script: the script's frame after the window's last one (else 0)
};

/// Parses `args` against `options` (and positional names), rejecting unknown options and
/// stray words (a word no option takes and no positional name accepts). Throws UsageError
/// with Boost's message made readable, or naming the stray words.
boost::program_options::variables_map parseArgs(
    const std::vector<std::string>& args, const boost::program_options::options_description& options,
    const boost::program_options::positional_options_description* positional = nullptr);

/// The candidate closest to `word` when `word` is a likely typo of it (one edit, or two for
/// words of five letters or more; a swap of neighbours counts as one); empty otherwise.
std::string nearestWord(const std::string& word, const std::vector<std::string>& candidates);

/// Adds --data DIR to `options`.
void addDataOption(boost::program_options::options_description& options);
/// Loads the model from --data (or the built-in data folder).
Model loadModelFrom(const boost::program_options::variables_map& vm);

}  // namespace kumite
