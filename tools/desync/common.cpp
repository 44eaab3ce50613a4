#include "common.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "kumite/sim/hash.h"
#include "kumite/sim/state_diff.h"
#include "kumite/sim/state_text.h"

namespace po = boost::program_options;

namespace kumite::desync {

void addReportOptions(po::options_description& o) {
  o.add_options()("json", po::value<std::string>()->value_name("FILE"), "also write the report as JSON to FILE")(
      "progress", "show progress on stderr even when it is not a terminal")("quiet", "no progress lines");
}

bool showProgress(const po::variables_map& vm) { return !vm.count("quiet") && (vm.count("progress") || app::stderrIsTerminal()); }

void writeJsonIfAsked(const po::variables_map& vm, const nlohmann::ordered_json& j) {
  if (vm.count("json")) app::writeJson(vm["json"].as<std::string>(), j);
}

nlohmann::ordered_json differencesJson(const MatchState& a, const MatchState& b, const Model& model, std::size_t max) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const FieldDifference& d : stateDifferences(a, b, model)) {
    if (out.size() >= max) break;
    out.push_back({{"key", d.field.key},
                   {"fighter", d.field.fighter},
                   {"part", d.field.part},
                   {"quantity", d.field.quantity},
                   {"unit", d.field.unit},
                   {"a", d.field.value},
                   {"b", d.other},
                   {"diff", d.other - d.field.value}});
  }
  return out;
}

std::vector<std::string> dumpStates(const std::string& dir, const std::string& stem, const MatchState& a,
                                    const std::string& label_a, const MatchState& b, const std::string& label_b,
                                    const Model& model) {
  std::filesystem::create_directories(dir);
  const std::string pa = (std::filesystem::path(dir) / (stem + "-" + label_a + ".txt")).string();
  const std::string pb = (std::filesystem::path(dir) / (stem + "-" + label_b + ".txt")).string();
  writeStateText(pa, a, model);
  writeStateText(pb, b, model);
  return {pa, pb};
}

std::string finalLine(const MatchState& s, const Model& model) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "frame=%u hash=%s score=%d:%d", s.frame, hashHex(s.hash(model)).c_str(), s.fighters[0].score,
                s.fighters[1].score);
  return buf;
}

}  // namespace kumite::desync
