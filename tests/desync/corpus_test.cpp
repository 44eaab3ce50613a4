// The fuzz targets' seed corpora (tools/fuzz/state_corpus, record_corpus: records of version
// 1 and of version 2, the match stream in a file): the committed files decode with today's code, so the fuzzers start from valid
// inputs. The state fuzzer writes the current model's hash into its input (bytes 6-13) before decoding, so a change of parameters
// does not stale the state seeds; a change of the byte layout does, and then this test fails: regenerate them.

#include <catch2/catch.hpp>
#include <fstream>
#include <iterator>
#include <map>

#include "../support.h"
#include "game/match_record.h"
#include "game/record_file.h"
#include "kumite/sim/scenario.h"
#include "kumite/sim/world.h"

using namespace kumite;

namespace {

std::filesystem::path fuzzDir() { return std::filesystem::path(KUMITE_DATA_DIR) / ".." / "tools" / "fuzz"; }

std::vector<std::pair<std::string, std::vector<std::uint8_t>>> samples() {
  const Model& m = test::builtinModel();
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> out;
  World w(m);
  w.load(initialState(m));
  MatchRecord r;
  r.model_hash = m.hash();
  r.simulation_hash = m.simulationHash();
  r.seed = 7;
  r.start_distance = m.physics.start_distance;
  r.names = {"host", "joiner"};
  r.input_delay = 2;
  r.hash_interval = 30;
  out.emplace_back("state_corpus/frame0.bin", w.save().toBytes(m));
  std::map<std::uint32_t, MatchState> keyframes;
  for (std::uint32_t f = 0; f < 150; ++f) {
    const std::array<Action, 2> a{scenarioAction(m, Scenario::Sparring, 7, 0, f), scenarioAction(m, Scenario::Sparring, 7, 1, f)};
    r.actions.push_back(a);
    w.step(a[0], a[1]);
    if (w.frame() % 30 == 0) r.checks.push_back({w.frame(), w.save().hash(m), w.save().hash(m), 0});
    if (w.frame() % kRecordKeyframeInterval == 0) keyframes.emplace(w.frame(), w.save());
    if (w.frame() % 50 == 0) out.emplace_back("state_corpus/frame" + std::to_string(w.frame()) + ".bin", w.save().toBytes(m));
  }
  r.desyncs.push_back({60, "desync at frame 60: f0.rail.vel (fighter 0, rail, velocity): 0 vs 1e-06"});
  r.final_frame = w.frame();
  r.final_hash = w.save().hash(m);
  r.end = RecordEnd::FrameLimit;
  r.agreed = true;
  r.reason = "stopped after frame 150";
  MatchRecord v1 = r;  // version 1 predates the crouch: its actions without it
  for (auto& pair : v1.actions)
    for (Action& x : pair) x.crouch = 0;
  out.emplace_back("record_corpus/sparring150.bin", v1.toBytes());
  Record v2 = recordOfNetworkMatch(m, r, keyframes);
  v2.program_version = "kumite 0.0.0";  // the seeds do not change with the version
  out.emplace_back("record_corpus/sparring150-v2.bin", encodeRecord(v2));
  MatchRecord empty = v1;
  empty.actions.clear();
  empty.checks.clear();
  empty.desyncs.clear();
  out.emplace_back("record_corpus/empty.bin", empty.toBytes());
  return out;
}

}  // namespace

TEST_CASE("the committed state and record fuzz seeds decode with today's code", "[corpus]") {
  const Model& m = test::builtinModel();
  for (const auto& [name, bytes] : samples()) {
    const auto path = fuzzDir() / name;
    INFO(path.string() << " (regenerate: desync_tests \"[.corpus]\")");
    std::ifstream in(path, std::ios::binary);
    REQUIRE(in);
    std::vector<std::uint8_t> file{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (name.rfind("state_", 0) == 0) {
      REQUIRE(file.size() > 14);
      const std::uint64_t h = m.simulationHash();
      for (int i = 0; i < 8; ++i) file[6 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(h >> (8 * i));
      CHECK_NOTHROW(MatchState::fromBytes(file, m));
    } else {
      CHECK_NOTHROW(decodeRecord(file));
    }
  }
}

TEST_CASE("regenerate the state and record fuzz corpora", "[.corpus]") {
  for (const auto& [name, bytes] : samples()) {
    std::filesystem::create_directories((fuzzDir() / name).parent_path());
    std::ofstream(fuzzDir() / name, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }
}

// A fuzz finding (record_fuzz): version 1 never checked its texts, so a record with a reason
// that is not UTF-8, or a long text cut inside a character, read as entries the stream codec
// refuses, and could not be saved again.
TEST_CASE("a version-1 record with texts the stream refuses still reads and saves again", "[record]") {
  MatchRecord r;
  r.model_hash = 1;
  r.names = {"h\xc3\xa9te", "join"};
  r.hash_interval = 30;
  r.desyncs.push_back({30, std::string(kMaxStreamTextBytes - 1, 'x') + "\xc3\xa9 and more"});  // cut inside "é"
  r.reason = "bye \xff\xfe";
  r.end = RecordEnd::PeerLost;
  const Record rec = decodeRecord(r.toBytes());
  const Record again = decodeRecord(encodeRecord(rec));
  CHECK(again.entries.size() == rec.entries.size());
  CHECK(again.header().names[0] == "h\xc3\xa9te");
  const auto& end = std::get<StreamEnd>(again.entries.back());
  CHECK(end.reason == "(unreadable text)");
  for (const StreamEntry& e : again.entries)
    if (const auto* d = std::get_if<StreamDesync>(&e)) CHECK(d->text == std::string(kMaxStreamTextBytes - 1, 'x'));
}
