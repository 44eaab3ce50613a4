#pragma once
// What every kumite-desync subcommand shares: its exit codes, the failure type, JSON output,
// progress, and the state-file helpers.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/cli.h"
#include "kumite/sim/match_state.h"
#include "kumite/sim/model.h"

namespace kumite::desync {

/// Exit codes of every subcommand.
enum ExitCode : int {
  kPassed = 0,    ///< every check held
  kFailed = 1,    ///< a check failed (the report says which)
  kUsage = 2,     ///< bad command line
  kBadInput = 3,  ///< unreadable or malformed data, state or record file
};

/// A subcommand: its name, one line about it, and its entry point (args without the name).
struct Subcommand {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>& args);
};

int runSynctest(const std::vector<std::string>& args);
int runMatch(const std::vector<std::string>& args);
int runVerify(const std::vector<std::string>& args);
int runDump(const std::vector<std::string>& args);
int runDiff(const std::vector<std::string>& args);
int runFields(const std::vector<std::string>& args);

/// Adds --json FILE, --progress and --quiet to `o`.
void addReportOptions(boost::program_options::options_description& o);
/// Whether progress lines are shown (--progress, or stderr a terminal, unless --quiet).
bool showProgress(const boost::program_options::variables_map& vm);
/// Writes `j` to --json FILE when given.
void writeJsonIfAsked(const boost::program_options::variables_map& vm, const nlohmann::ordered_json& j);

/// The differences of `a` and `b` as JSON (largest first, at most `max` of them).
nlohmann::ordered_json differencesJson(const MatchState& a, const MatchState& b, const Model& model, std::size_t max = 64);

/// Writes both states' text forms as DIR/<stem>-<label>.txt; returns the paths written.
std::vector<std::string> dumpStates(const std::string& dir, const std::string& stem, const MatchState& a,
                                    const std::string& label_a, const MatchState& b, const std::string& label_b,
                                    const Model& model);

/// "frame=<N> hash=<16 hex> score=<a>:<b>" for `s`.
std::string finalLine(const MatchState& s, const Model& model);

}  // namespace kumite::desync
