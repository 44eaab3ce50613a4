// kumite-desync verify RECORD: re-simulates a match record and checks its hashes.

#include "verify.h"

#include <cstdio>
#include <iostream>
#include <set>

#include "common.h"

namespace po = boost::program_options;

namespace kumite::desync {

RecordVerdict verifyMatchRecord(const Record& record, const Model& model, const VerifyProgress& progress) {
  RecordVerdict v;
  v.report = verifyRecord(model, record, progress);
  const VerifyReport& r = v.report;
  if (!r.error.empty()) {
    v.summary = "cannot follow the record: " + r.error;
    return v;
  }
  // A disagreement the re-simulation finds at frame X is one the players saw when they logged
  // a desync at X, or at the first hash check after X (a snapshot of a drifted state taken
  // between two checks shows the drift before the players' next check does).
  std::set<std::uint32_t> logged;
  for (const StreamEntry& e : record.entries)
    if (const auto* d = std::get_if<StreamDesync>(&e)) logged.insert(d->frame);
  v.desyncs_recorded = static_cast<int>(logged.size());
  const std::uint32_t interval = record.header().hash_interval;
  for (std::uint32_t x : r.disagreement_frames) {
    const auto it = logged.lower_bound(x);
    if (it != logged.end() && *it - x < interval) {
      ++v.explained;
    } else if (!v.first_unexplained) {
      v.first_unexplained = x;
    }
  }
  const bool end_ok = r.end && r.end_matches;
  v.passed = !v.first_unexplained && end_ok;
  const std::string checked =
      std::to_string(r.hashes_checked) + " recorded hashes checked over " + std::to_string(r.frames) + " frames";
  if (v.first_unexplained) {
    std::string what;
    for (const VerifyReport::Disagreement& d : r.disagreements)
      if (d.frame == *v.first_unexplained && what.empty()) what = ": " + d.text;
    v.summary = "FIRST DISAGREES at frame " + std::to_string(*v.first_unexplained) + what + " (" + checked +
                "), and the record logs no desync there";
  } else if (!r.end) {
    v.summary = "the record has no end entry (" + checked + ", all agree): the match was cut short";
  } else if (!r.end_matches) {
    v.summary = "the final state differs from the record's end (frame " + std::to_string(r.end->final_frame) + "): " + checked;
  } else {
    v.summary = "verified: " + checked + ", the final state (frame " + std::to_string(r.end->final_frame) + ") reached exactly; ";
    v.summary += v.explained == 0
                     ? std::string("every hash agrees")
                     : std::to_string(v.explained) +
                           (v.explained == 1 ? " disagreement, and it is a desync" : " disagreements, each a desync") +
                           " the players logged (the drifted state is in the record, followed from its snapshot)";
  }
  return v;
}

int runVerify(const std::vector<std::string>& args) {
  po::options_description o("kumite-desync verify RECORD: re-simulate a match record and check every recorded hash");
  o.add_options()("help,h", "show this help")("record", po::value<std::string>()->value_name("RECORD"),
                                              "the match record (kumite host/join --record, any record kumite replay plays)");
  addReportOptions(o);
  app::addDataOption(o);
  po::positional_options_description pos;
  pos.add("record", 1);
  const auto vm = app::parseArgs(args, o, &pos);
  if (vm.count("help")) {
    std::cout << "usage: kumite-desync verify RECORD\n\n"
              << o
              << "\nThe re-simulation is kumite replay --headless's; a record verifies when every disagreement it finds is a\n"
                 "desync the players logged and the end is reached exactly. Exit 0 when the record verifies, 1 when it\n"
                 "disagrees, 3 when it cannot be read.\n";
    return 0;
  }
  if (!vm.count("record")) throw app::UsageError("verify needs a match record: kumite-desync verify RECORD");
  const Model model = app::loadModelFrom(vm);
  const std::string path = vm["record"].as<std::string>();
  Record record;
  try {
    record = loadRecord(path);
  } catch (const RecordError& e) {
    std::fprintf(stderr, "kumite-desync: %s\n", e.what());
    return kBadInput;
  }
  const bool show = showProgress(vm);
  const RecordVerdict v = verifyMatchRecord(record, model, [show](std::uint32_t done, std::uint32_t total) {
    if (show) std::fprintf(stderr, "\rverify: frame %u of %u", done, total);
  });
  if (show) std::fprintf(stderr, "\n");
  // The re-simulation's report, without its own verdict line (which counts every
  // disagreement as a failure): the harness's verdict takes its place.
  std::string text = verifyText(v.report, model);
  if (const auto last = text.rfind("\nverify: "); last != std::string::npos && v.report.error.empty()) text.resize(last + 1);
  std::cout << path << ": record version " << record.version << ", " << v.desyncs_recorded << " desyncs logged by the players\n"
            << text << v.summary << "\nverify: " << (v.passed ? "PASSED" : "FAILED") << "\n";
  nlohmann::ordered_json j = verifyJson(v.report, model);
  j["subcommand"] = "verify";
  j["record"] = path;
  j["passed"] = v.passed;
  j["summary"] = v.summary;
  j["desyncs_recorded"] = v.desyncs_recorded;
  j["explained"] = v.explained;
  j["first_unexplained"] = v.first_unexplained ? nlohmann::ordered_json(*v.first_unexplained) : nlohmann::ordered_json();
  writeJsonIfAsked(vm, j);
  return v.passed ? kPassed : kFailed;
}

}  // namespace kumite::desync
