// kumite-desync dump STATE: one state file (MatchState bytes or the text form) printed in the
// text form; and kumite-desync fields: the name of every field.

#include <iostream>

#include "common.h"
#include "kumite/sim/state_fields.h"
#include "kumite/sim/state_text.h"

namespace po = boost::program_options;

namespace kumite::desync {

int runDump(const std::vector<std::string>& args) {
  po::options_description o("kumite-desync dump STATE: print a state in the readable text form");
  o.add_options()("help,h", "show this help")("state", po::value<std::string>()->value_name("STATE"), "the state file");
  app::addDataOption(o);
  po::positional_options_description pos;
  pos.add("state", 1);
  const auto vm = app::parseArgs(args, o, &pos);
  if (vm.count("help")) {
    std::cout << "usage: kumite-desync dump STATE\n\n"
              << o << "\nSTATE holds MatchState bytes (as in snapshots and the peers' --dump-dir .kms files) or the text form.\n";
    return 0;
  }
  if (!vm.count("state")) throw app::UsageError("dump needs a state file: kumite-desync dump STATE");
  const Model model = app::loadModelFrom(vm);
  std::cout << stateText(readStateFile(vm["state"].as<std::string>(), model), model);
  return kPassed;
}

int runFields(const std::vector<std::string>& args) {
  po::options_description o("kumite-desync fields: the name of every state field, with its meaning");
  o.add_options()("help,h", "show this help");
  app::addDataOption(o);
  const auto vm = app::parseArgs(args, o);
  if (vm.count("help")) {
    std::cout
        << o
        << "\nThe names are those of --inject FIELD:EPS:FRAME, the peers' --debug-perturb FIELD:EPS:FRAME and the text form.\n";
    return 0;
  }
  const Model model = app::loadModelFrom(vm);
  for (const StateField& f : stateFields(initialState(model), model)) {
    std::string where = f.fighter >= 0 ? "fighter " + std::to_string(f.fighter) : "match";
    if (!f.part.empty()) where += ", " + f.part;
    std::cout << f.key << "  (" << where << ", " << f.quantity << (f.unit.empty() ? "" : ", " + f.unit) << ")\n";
  }
  return kPassed;
}

}  // namespace kumite::desync
