// The match stream codec: every entry round-trips; truncated, oversized, out-of-range and
// non-finite bytes are refused with a DecodeError that says what was wrong.

#include "game/match_stream.h"

#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "../support.h"
#include "game/stream_builder.h"
#include "kumite/sim/bytes.h"
#include "kumite/sim/scenario.h"

using namespace kumite;

namespace {

Action sampleAction(std::uint32_t frame) {
  Action a;
  for (std::size_t i = 0; i < a.target.size(); ++i)
    a.target[i] = static_cast<std::int16_t>(static_cast<int>(frame * 31 + i * 1001) % 60000 - 30000);
  a.rail = static_cast<std::int16_t>(static_cast<int>(frame % 2001) - 1000);
  a.crouch = static_cast<std::int16_t>(1000 - static_cast<int>(frame * 7 % 2001));
  return a;
}

StreamFrames sampleFrames(std::uint32_t first, std::size_t count) {
  StreamFrames f;
  f.first_frame = first;
  for (std::size_t k = 0; k < count; ++k) {
    const auto frame = first + static_cast<std::uint32_t>(k);
    StreamFrame sf;
    sf.actions = {sampleAction(frame), sampleAction(frame + 7)};
    // Tasks change every fourth frame, so batches hold both task flags.
    const std::uint32_t given = frame - frame % 4;
    sf.tasks[0] = {Task::move(Eigen::Vector3d(0.25, -0.5, 1.375 + given * 1e-3), given), Task::punch(HitTarget::Head, given)};
    // and one of them is a curved punch, so the samples carry a path.
    const PunchPath hook =
        PunchPath::through({Eigen::Vector3d(0.3, -0.2, 1.4), Eigen::Vector3d(0.5, -0.5, 1.45), Eigen::Vector3d(0.9, -0.05, 1.5)});
    sf.tasks[1] = {Task{}, Task::curvedPunch(HitTarget::Chest, hook, given + 1)};
    f.frames.push_back(sf);
  }
  return f;
}

StreamHeader sampleHeader() {
  StreamHeader h;
  h.program_version = "kumite 0.1.0";
  h.model_hash = 0x0123456789abcdefull;
  h.seed = 0xfeedfacecafebeefull;
  h.start_distance = 1.125;
  h.names = {"Chōjūrō 空手", "guest"};
  h.hash_interval = 30;
  h.input_delay = 3;
  h.game_speed = 0.5f;
  h.paused = true;
  return h;
}

// One entry of every kind, every field holding something non-trivial; the names are the fuzz
// corpus file names.
std::vector<std::pair<std::string, StreamEntry>> samples() {
  const Model& m = test::builtinModel();
  MatchState s = initialState(m);
  s.frame = 977;
  s.fighters[1].score = 3;
  StreamEnd end;
  end.final_frame = 1800;
  end.final_hash = 0x8badf00ddeadbeefull;
  end.score = {5, 7};
  end.result = MatchResult::SecondWins;
  end.end = RecordEnd::MatchOver;
  end.agreed = true;
  end.reason = "match over";
  return {
      {"stream_1_header", sampleHeader()},
      {"stream_2_snapshot", snapshotOf(s, m)},
      {"stream_3_frames", sampleFrames(100, 9)},
      {"stream_3_frames_full", sampleFrames(4000, kMaxStreamBatch)},
      {"stream_4_control", StreamControl{450, 0.25f, false}},
      {"stream_5_hash", StreamHash{300, 0x8badf00ddeadbeefull}},
      {"stream_6_desync", StreamDesync{60, "fighters[0].joint_vel: 1 value, max |diff| 1e-06"}},
      {"stream_7_end", end},
  };
}

template <typename T>
std::vector<std::uint8_t> patchedLe(std::vector<std::uint8_t> b, std::size_t at, T v) {
  ByteWriter w;
  w.uint(v);
  for (std::size_t i = 0; i < sizeof(T); ++i) b.at(at + i) = w.bytes()[i];
  return b;
}

std::vector<std::uint8_t> patched(std::vector<std::uint8_t> b, std::size_t at, std::uint8_t v) {
  return patchedLe(std::move(b), at, v);
}

std::vector<std::uint8_t> patchedF32(std::vector<std::uint8_t> b, std::size_t at, float v) {
  return patchedLe(std::move(b), at, std::bit_cast<std::uint32_t>(v));
}

std::vector<std::uint8_t> patchedF64(std::vector<std::uint8_t> b, std::size_t at, double v) {
  return patchedLe(std::move(b), at, std::bit_cast<std::uint64_t>(v));
}

std::string refusal(const std::vector<std::uint8_t>& b) {
  try {
    decodeStreamEntry(b);
  } catch (const DecodeError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::filesystem::path corpusDir() {
  if (const char* dir = std::getenv("KUMITE_STREAM_CORPUS_DIR")) return dir;
  return std::filesystem::path(KUMITE_DATA_DIR) / ".." / "tools" / "fuzz" / "stream_corpus";
}

// Header offsets after program_version ("kumite 0.1.0", 12 bytes) and the names.
constexpr std::size_t kHeaderSeed = 7 + 2 + 12 + 8;
constexpr std::size_t kHeaderDistance = kHeaderSeed + 8;
constexpr std::size_t kHeaderName1 = kHeaderDistance + 8 + 2 + std::string_view("Chōjūrō 空手").size();  // count of "guest"
constexpr std::size_t kHeaderHashInterval = kHeaderName1 + 2 + 5;
constexpr std::size_t kHeaderInputDelay = kHeaderHashInterval + 2;
// Offsets in a Frames entry: frame k's actions and tasks (the first frame carries tasks).
constexpr std::size_t kFrame0Tasks = 7 + 72;  // the tasks flag of frame 0

}  // namespace

TEST_CASE("every match stream entry survives encode and decode unchanged", "[stream]") {
  for (const auto& [name, e] : samples()) {
    INFO(name);
    const auto bytes = encodeStreamEntry(e);
    CHECK(bytes.size() <= kMaxStreamEntryBytes);
    CHECK(bytes[0] == static_cast<std::uint8_t>(kindOf(e)));
    CHECK(decodeStreamEntry(bytes) == e);
  }
}

TEST_CASE("the documented sizes of stream entries hold", "[stream]") {
  CHECK(encodeStreamEntry(StreamControl{1, 1.0f, false}).size() == 10);
  CHECK(encodeStreamEntry(StreamHash{1, 2}).size() == 13);
  // Frames: 7 bytes of framing, 73 per frame, 4 x 67 = 268 more when the tasks change.
  const StreamFrames same = [] {
    StreamFrames f = sampleFrames(0, 1);
    f.frames.push_back(f.frames[0]);
    f.frames.push_back(f.frames[0]);
    return f;
  }();
  CHECK(encodeStreamEntry(same).size() == 7 + 3 * 73 + 268);
}

TEST_CASE("every truncation of every stream entry is refused", "[stream]") {
  for (const auto& [name, e] : samples()) {
    const auto bytes = encodeStreamEntry(e);
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      INFO(name << " cut to " << n << " of " << bytes.size() << " bytes");
      CHECK_THROWS_AS(decodeStreamEntry(std::span(bytes.data(), n)), DecodeError);
    }
    auto longer = bytes;
    longer.push_back(0);
    INFO(name << " with a trailing byte");
    CHECK_THAT(refusal(longer), Catch::Contains("trailing"));
  }
}

TEST_CASE("stream entries of unknown kinds, magic or version are refused", "[stream]") {
  const auto header = encodeStreamEntry(sampleHeader());
  CHECK_THAT(refusal(patched(header, 0, 0)), Catch::Contains("unknown kind 0"));
  CHECK_THAT(refusal(patched(header, 0, 8)), Catch::Contains("unknown kind 8"));
  CHECK_THAT(refusal(patched(header, 0, 255)), Catch::Contains("unknown kind 255"));
  CHECK_THAT(refusal(patched(header, 1, 'X')), Catch::Contains("bad magic"));
  CHECK_THAT(refusal(patchedLe<std::uint16_t>(header, 5, 4)), Catch::Contains("version 4, this program reads version 3"));
  // Versions 1 and 2, before the crouch: an earlier Kumite's, refused with that reason.
  CHECK_THAT(refusal(patchedLe<std::uint16_t>(header, 5, 1)), Catch::Contains("version 1 was written by an earlier Kumite"));
  CHECK_THAT(refusal(patchedLe<std::uint16_t>(header, 5, 2)),
             Catch::Contains("version 2 was written by an earlier Kumite") && Catch::Contains("no crouch command"));
  CHECK_THAT(refusal({}), Catch::Contains("empty"));
}

TEST_CASE("stream entries with out-of-range enums and booleans are refused", "[stream]") {
  const auto header = encodeStreamEntry(sampleHeader());
  CHECK_THAT(refusal(patched(header, header.size() - 1, 2)), Catch::Contains("paused: 2 is not a boolean"));
  CHECK_THAT(refusal(patched(header, kHeaderInputDelay, 31)), Catch::Contains("input_delay: 31"));
  CHECK_THAT(refusal(patchedLe<std::uint16_t>(header, kHeaderHashInterval, 0)), Catch::Contains("hash_interval"));

  const auto frames = encodeStreamEntry(sampleFrames(100, 9));
  const std::size_t task0 = kFrame0Tasks + 1;  // fighter 0, left hand
  CHECK_THAT(refusal(patched(frames, task0, 3)), Catch::Contains("task kind 3"));
  CHECK_THAT(refusal(patched(frames, task0 + 1, 3)), Catch::Contains("task target 3"));
  CHECK_THAT(refusal(patched(frames, task0 + 1, 1)), Catch::Contains("only a Punch has a target"));
  CHECK_THAT(refusal(patched(frames, task0 + 67 + 1, 0)), Catch::Contains("a Punch needs a target"));
  // The path (PathBytes, at offset 30 of a task): only a Punch has one, of size 0 or 6.
  CHECK_THAT(refusal(patched(frames, task0 + 30, 6)), Catch::Contains("only a Punch has a path"));
  CHECK_THAT(refusal(patched(frames, task0 + 30, 2)), Catch::Contains("path size 2"));
  CHECK_THAT(refusal(patched(frames, task0 + 31, 1)), Catch::Contains("waypoints without a path"));
  CHECK_THAT(refusal(patched(frames, kFrame0Tasks, 2)), Catch::Contains("tasks flag: 2"));
  CHECK_THAT(refusal(patched(frames, kFrame0Tasks, 0)), Catch::Contains("must carry the tasks"));
  CHECK_THAT(refusal(patchedLe<std::int16_t>(frames, 7 + 32, 1001)), Catch::Contains("rail: 1001"));
  CHECK_THAT(refusal(patchedLe<std::int16_t>(frames, 7, -32768)), Catch::Contains("-32768"));
  CHECK_THAT(refusal(patchedLe<std::int16_t>(frames, 7 + 34, 1001)), Catch::Contains("crouch: 1001 is outside ±1000"));
  // Frame 1 repeats frame 0's tasks (flag 0); re-sending them unchanged is not canonical.
  const StreamFrames two = [] {
    StreamFrames f = sampleFrames(0, 1);
    f.frames.push_back(f.frames[0]);
    return f;
  }();
  auto noncanonical = encodeStreamEntry(two);
  const std::size_t flag1 = 7 + 341 + 72;
  REQUIRE(noncanonical.at(flag1) == 0);
  noncanonical[flag1] = 1;
  const auto tasks0 =
      std::vector<std::uint8_t>(noncanonical.begin() + kFrame0Tasks + 1, noncanonical.begin() + kFrame0Tasks + 269);
  noncanonical.insert(noncanonical.begin() + flag1 + 1, tasks0.begin(), tasks0.end());
  CHECK_THAT(refusal(noncanonical), Catch::Contains("not the canonical encoding"));

  StreamEnd end;
  end.final_frame = 10;
  const auto e = encodeStreamEntry(end);
  CHECK_THAT(refusal(patched(e, 21, 4)), Catch::Contains("result 4"));
  CHECK_THAT(refusal(patched(e, 22, 5)), Catch::Contains("end 5"));
  CHECK_THAT(refusal(patched(e, 23, 7)), Catch::Contains("agreed: 7"));
  CHECK_THAT(refusal(patchedLe<std::int32_t>(e, 13, -1)), Catch::Contains("score: negative"));
}

TEST_CASE("stream entries holding NaN, infinity or out-of-range numbers are refused", "[stream]") {
  const auto header = encodeStreamEntry(sampleHeader());
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CHECK_THAT(refusal(patchedF64(header, kHeaderDistance, nan)), Catch::Contains("start_distance: not a finite number"));
  CHECK_THAT(refusal(patchedF64(header, kHeaderDistance, -inf)), Catch::Contains("start_distance: not a finite number"));
  CHECK_THAT(refusal(patchedF64(header, kHeaderDistance, 10.5)), Catch::Contains("outside [0, 10]"));
  CHECK_THAT(refusal(patchedF32(header, header.size() - 5, std::numeric_limits<float>::quiet_NaN())),
             Catch::Contains("game_speed: not a finite"));
  CHECK_THAT(refusal(patchedF32(header, header.size() - 5, 1.5f)), Catch::Contains("outside [0.12, 1.0]"));
  CHECK_THAT(refusal(patchedF32(header, header.size() - 5, 0.0f)), Catch::Contains("outside [0.12, 1.0]"));

  const auto control = encodeStreamEntry(StreamControl{450, 0.25f, false});
  CHECK_THAT(refusal(patchedF32(control, 5, std::numeric_limits<float>::infinity())),
             Catch::Contains("game_speed: not a finite"));

  const auto frames = encodeStreamEntry(sampleFrames(100, 9));
  const std::size_t position = kFrame0Tasks + 1 + 2;
  CHECK_THAT(refusal(patchedF64(frames, position, nan)), Catch::Contains("task position: not a finite number"));
  CHECK_THAT(refusal(patchedF64(frames, position + 8, inf)), Catch::Contains("task position: not a finite number"));
  CHECK_THAT(refusal(patchedF64(frames, position + 16, 100.5)), Catch::Contains("within ±100 m"));
}

TEST_CASE("oversized stream entries, counts and texts are refused", "[stream]") {
  std::vector<std::uint8_t> huge(kMaxStreamEntryBytes + 1, 5);
  CHECK_THAT(refusal(huge), Catch::Contains("more than the limit"));

  const auto frames = encodeStreamEntry(sampleFrames(100, 9));
  CHECK_THAT(refusal(patchedLe<std::uint16_t>(frames, 5, 0)), Catch::Contains("frame count 0"));
  CHECK_THAT(refusal(patchedLe<std::uint16_t>(frames, 5, kMaxStreamBatch + 1)), Catch::Contains("frame count 241"));
  CHECK_THAT(refusal(patchedLe<std::uint16_t>(frames, 5, 10)), Catch::Contains("truncated"));
  CHECK_THAT(refusal(patchedLe<std::uint32_t>(frames, 1, 0xfffffffcu)), Catch::Contains("past 4294967295"));

  const auto snapshot = encodeStreamEntry(samples()[1].second);
  CHECK_THAT(refusal(patchedLe<std::uint32_t>(snapshot, 5, kMaxStreamSnapshotBytes + 1)), Catch::Contains("state length 16385"));
  CHECK_THAT(refusal(patchedLe<std::uint32_t>(snapshot, 5, 0)), Catch::Contains("state length 0"));
  CHECK_THAT(refusal(patchedLe<std::uint32_t>(snapshot, 5, 0xffffffffu)), Catch::Contains("state length"));
  CHECK_THAT(refusal(patched(snapshot, 9, 'X')), Catch::Contains("bad magic"));

  StreamHeader h = sampleHeader();
  h.names[1] = std::string(kMaxStreamNameBytes + 1, 'a');
  CHECK_THROWS_AS(encodeStreamEntry(h), std::invalid_argument);
  h.names[1] = "tab\there";
  CHECK_THROWS_AS(encodeStreamEntry(h), std::invalid_argument);
  // A name one byte too long, written by hand: its count is refused before the bytes are read.
  auto header = encodeStreamEntry(sampleHeader());
  header = patchedLe<std::uint16_t>(header, kHeaderName1, 33);
  CHECK_THAT(refusal(header), Catch::Contains("name: 33 bytes, more than the limit of 32"));
  // A terminal escape in a desync text.
  auto desync = encodeStreamEntry(StreamDesync{60, "abc"});
  desync = patched(desync, 7, 0x1b);
  CHECK_THAT(refusal(desync), Catch::Contains("control or formatting character"));
  CHECK_THROWS_AS(encodeStreamEntry(StreamDesync{1, std::string(kMaxStreamTextBytes + 1, 'x')}), std::invalid_argument);
}

TEST_CASE("stream entry helpers name kinds and frames", "[stream]") {
  for (const auto& [name, e] : samples()) {
    INFO(name);
    CHECK(name.find(std::string(streamKindName(kindOf(e)))) != std::string::npos);
  }
  CHECK(frameOf(sampleFrames(100, 3)) == 100);
  CHECK(sampleFrames(100, 3).endFrame() == 103);
  CHECK(frameOf(StreamHash{300, 1}) == 300);
  CHECK(frameOf(sampleHeader()) == 0);
  CHECK(streamKindName(static_cast<StreamKind>(0)) == "unknown");
}

TEST_CASE("the committed stream fuzz corpus is the current encoding of the samples", "[stream]") {
  for (const auto& [name, e] : samples()) {
    const auto path = corpusDir() / (name + ".bin");
    INFO(path.string() << " (regenerate: stream_tests \"[.corpus]\")");
    std::ifstream in(path, std::ios::binary);
    REQUIRE(in);
    const std::vector<std::uint8_t> file{std::istreambuf_iterator<char>(in), {}};
    CHECK(file == encodeStreamEntry(e));
  }
}

TEST_CASE("regenerate the stream fuzz corpus", "[.corpus]") {
  std::filesystem::create_directories(corpusDir());
  for (const auto& [name, e] : samples()) {
    const auto b = encodeStreamEntry(e);
    std::ofstream out(corpusDir() / (name + ".bin"), std::ios::binary);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    REQUIRE(out);
  }
}
