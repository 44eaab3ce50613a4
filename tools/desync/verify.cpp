// kumite-desync verify RECORD: re-simulates a match record and checks its hashes.

#include "verify.h"

#include <iostream>
#include <map>
#include <set>

#include "common.h"
#include "kumite/sim/hash.h"
#include "kumite/sim/world.h"

namespace po = boost::program_options;

namespace kumite::desync {

RecordVerdict verifyRecord(const MatchRecord& r, const Model& model) {
  RecordVerdict v;
  v.desyncs_recorded = static_cast<int>(r.desyncs.size());
  if (r.model_hash != model.hash()) {
    v.summary = "the record was made with another model (model hash " + hashHex(r.model_hash) + ", this data " + hashHex(model.hash()) +
                "): use --data";
    return v;
  }
  // The host's hash of each checked frame (the last one recorded wins: a joiner re-sends its
  // hashes after a repair, and the host's never change).
  std::map<std::uint32_t, std::uint64_t> canonical;
  for (const MatchRecord::Check& c : r.checks) canonical[c.frame] = r.local_fighter == 0 ? c.own : c.peer;
  v.checks = static_cast<int>(canonical.size());
  std::set<std::uint32_t> desync_frames;
  for (const MatchRecord::Desync& d : r.desyncs) desync_frames.insert(d.frame);

  World w(model);
  MatchState s = initialState(model, r.start_distance);
  w.load(s);
  auto judge = [&](std::uint32_t frame, const MatchState& st) {
    const auto it = canonical.find(frame);
    if (it == canonical.end()) return true;
    if (st.hash(model) == it->second) {
      ++v.checks_verified;
      return true;
    }
    v.first_disagreement = frame;
    v.explained = desync_frames.count(frame) > 0;
    return false;
  };
  bool ok = judge(0, s);
  for (std::size_t f = 0; ok && f < r.actions.size(); ++f) {
    if (!w.step(r.actions[f][0], r.actions[f][1]).stepped) break;
    s = w.save();
    ++v.frames;
    ok = judge(s.frame, s);
  }
  if (ok) {
    v.final_verified = s.frame == r.final_frame && s.hash(model) == r.final_hash;
    v.passed = v.final_verified;
    v.summary = v.final_verified ? "verified: " + std::to_string(v.checks_verified) + " hash checks and the final hash (frame " +
                                       std::to_string(r.final_frame) + ") agree with the re-simulation of " + std::to_string(v.frames) +
                                       " frames"
                                 : "the final hash disagrees: recorded frame " + std::to_string(r.final_frame) + " hash " +
                                       hashHex(r.final_hash) + ", re-simulated frame " + std::to_string(s.frame) + " hash " +
                                       hashHex(s.hash(model));
  } else if (v.explained) {
    v.passed = true;
    v.summary = "verified up to frame " + std::to_string(*v.first_disagreement) + " (" + std::to_string(v.checks_verified) +
                " hash checks agree); there the host's state leaves the actions' trajectory, as the record's desync at that frame "
                "says, and the record holds no snapshot to follow it further";
  } else {
    v.summary = "FIRST DISAGREES at frame " + std::to_string(*v.first_disagreement) + ": the host's recorded hash " +
                hashHex(canonical[*v.first_disagreement]) + ", re-simulated " + hashHex(s.hash(model)) + ", and the record logs no desync there";
  }
  return v;
}

int runVerify(const std::vector<std::string>& args) {
  po::options_description o("kumite-desync verify RECORD: re-simulate a match record and check every recorded hash");
  o.add_options()("help,h", "show this help")("record", po::value<std::string>()->value_name("RECORD"), "the match record (kumite host/join --record)")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the verdict as JSON to FILE");
  app::addDataOption(o);
  po::positional_options_description pos;
  pos.add("record", 1);
  const auto vm = app::parseArgs(args, o, &pos);
  if (vm.count("help")) {
    std::cout << "usage: kumite-desync verify RECORD\n\n" << o << "\nExit 0 when the record verifies, 1 when it disagrees.\n";
    return 0;
  }
  if (!vm.count("record")) throw app::UsageError("verify needs a match record: kumite-desync verify RECORD");
  const Model model = app::loadModelFrom(vm);
  const std::string path = vm["record"].as<std::string>();
  const MatchRecord r = MatchRecord::load(path);
  const RecordVerdict v = verifyRecord(r, model);
  std::cout << path << ": " << r.actions.size() << " frames, " << v.checks << " hash checks, " << v.desyncs_recorded
            << " desyncs recorded, ended " << recordEndName(r.end) << "\n"
            << v.summary << "\n";
  writeJsonIfAsked(vm, {{"subcommand", "verify"},
                        {"record", path},
                        {"passed", v.passed},
                        {"summary", v.summary},
                        {"frames", v.frames},
                        {"checks", v.checks},
                        {"checks_verified", v.checks_verified},
                        {"first_disagreement", v.first_disagreement ? nlohmann::json(*v.first_disagreement) : nlohmann::json()},
                        {"explained", v.explained},
                        {"final_verified", v.final_verified},
                        {"desyncs_recorded", v.desyncs_recorded}});
  return v.passed ? kPassed : kFailed;
}

}  // namespace kumite::desync
