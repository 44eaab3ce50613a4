// kumite-desync diff A B: what differs between two state files, field by field, largest
// first (whole-number fields, then real ones by size), with the drift it makes on the bodies.

#include <cstdio>
#include <iostream>

#include "common.h"
#include "kumite/sim/state_diff.h"
#include "kumite/sim/state_text.h"

namespace po = boost::program_options;

namespace kumite::desync {

int runDiff(const std::vector<std::string>& args) {
  po::options_description o("kumite-desync diff A B: list what differs between two states, largest first");
  o.add_options()("help,h", "show this help")("a", po::value<std::string>()->value_name("A"), "first state file")(
      "b", po::value<std::string>()->value_name("B"), "second state file")(
      "max", po::value<int>()->default_value(100)->value_name("N"), "list at most N fields (0: all)")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the differences as JSON to FILE");
  app::addDataOption(o);
  po::positional_options_description pos;
  pos.add("a", 1).add("b", 1);
  const auto vm = app::parseArgs(args, o, &pos);
  if (vm.count("help")) {
    std::cout << "usage: kumite-desync diff A B\n\n"
              << o << "\nA and B hold MatchState bytes or the text form. Exit 0 when they are identical, 1 when they differ.\n";
    return 0;
  }
  if (!vm.count("a") || !vm.count("b")) throw app::UsageError("diff needs two state files: kumite-desync diff A B");
  const int max = vm["max"].as<int>();
  if (max < 0) throw app::UsageError("--max must be 0 or more");
  const Model model = app::loadModelFrom(vm);
  const MatchState a = readStateFile(vm["a"].as<std::string>(), model);
  const MatchState b = readStateFile(vm["b"].as<std::string>(), model);
  const auto diffs = stateDifferences(a, b, model);
  nlohmann::ordered_json j = {
      {"subcommand", "diff"}, {"a", vm["a"].as<std::string>()}, {"b", vm["b"].as<std::string>()}, {"fields", diffs.size()}};
  if (diffs.empty()) {
    std::cout << "identical: every field matches bit for bit (frame " << a.frame << ")\n";
    j["differences"] = nlohmann::ordered_json::array();
    writeJsonIfAsked(vm, j);
    return kPassed;
  }
  const DriftSize drift = driftSize(a, b, model);
  std::cout << diffs.size() << (diffs.size() == 1 ? " field differs" : " fields differ") << " (frame " << a.frame << " vs "
            << b.frame << ")";
  char buf[200];
  std::snprintf(buf, sizeof buf, "; bodies up to %.4g mm apart (%s), velocities up to %.4g mm/s (%s)\n", drift.position_mm,
                drift.position_where.empty() ? "none moved" : drift.position_where.c_str(), drift.velocity_mm_s,
                drift.velocity_where.empty() ? "none" : drift.velocity_where.c_str());
  std::cout << buf;
  const std::size_t shown = max == 0 ? diffs.size() : std::min<std::size_t>(diffs.size(), static_cast<std::size_t>(max));
  for (std::size_t i = 0; i < shown; ++i) std::cout << "  " << describeDifference(diffs[i]) << "\n";
  if (shown < diffs.size()) std::cout << "  ... and " << diffs.size() - shown << " more (--max 0 lists all)\n";
  j["differences"] = differencesJson(a, b, model, diffs.size());
  j["drift"] = {{"position_mm", drift.position_mm},
                {"velocity_mm_s", drift.velocity_mm_s},
                {"position_where", drift.position_where},
                {"velocity_where", drift.velocity_where}};
  writeJsonIfAsked(vm, j);
  return kFailed;
}

}  // namespace kumite::desync
