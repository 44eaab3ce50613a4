// The wire format: round trips, the documented layout, and refusal of every kind of bad
// packet (truncated, corrupted, oversize, out of range) with a readable reason.

#include "net/wire.h"

#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "kumite/sim/bytes.h"

using namespace kumite;
using namespace kumite::net;

namespace {

Action sampleAction(std::uint32_t k) {
  Action a;
  for (std::size_t i = 0; i < a.target.size(); ++i)
    a.target[i] = static_cast<std::int16_t>(static_cast<int>((i * 2011 + k * 97ull) % 65535) - 32767);
  a.rail = static_cast<std::int16_t>(static_cast<int>((k * 331ull) % 2001) - 1000);
  a.crouch = static_cast<std::int16_t>(static_cast<int>((k * 577ull) % 2001) - 1000);
  return a;
}

FrameAction sampleFrame(std::uint32_t frame, std::size_t predicted) {
  FrameAction f;
  f.frame = frame;
  f.action = sampleAction(frame);
  for (std::size_t k = 0; k < predicted; ++k) f.predicted.push_back(sampleAction(frame + static_cast<std::uint32_t>(k) + 1));
  // The HUD bytes are opaque to the wire; these are the game layer's summary of a Move of the
  // left hand and a curved head Punch of the right one (src/game/hud_tasks.h).
  ByteWriter hud;
  hud.u8(1), hud.u8(0);
  for (float p : {0.25f, -0.5f, 1.375f}) hud.u32(std::bit_cast<std::uint32_t>(p));
  hud.u32(frame - 3);
  hud.u8(0);  // no path
  for (int i = 0; i < 18; ++i) hud.i16(0);
  hud.u8(2), hud.u8(1);
  for (int i = 0; i < 3; ++i) hud.u32(0);
  hud.u32(frame - 1);
  hud.u8(6);  // a path of 6 waypoints, mm
  for (int i = 0; i < 18; ++i) hud.i16(static_cast<std::int16_t>(100 * i - 700));
  std::copy(hud.bytes().begin(), hud.bytes().end(), f.hud.begin());
  return f;
}

// One message of every type, every field holding something non-trivial; the names are the
// fuzz corpus file names.
std::vector<std::pair<std::string, Message>> samples() {
  Hello hello;
  hello.model_hash = 0x0123456789abcdefull;
  hello.role = Role::Player;
  hello.name = "Chōjūrō 空手";
  hello.seed = 0xfeedfacecafebeefull;
  hello.start_distance = 1.125;
  Welcome welcome;
  welcome.fighter = 1;
  welcome.seed = 42;
  welcome.start_distance = 0.95;
  welcome.input_delay = 4;
  welcome.hash_interval = 60;
  welcome.game_speed = 0.5f;
  welcome.paused = true;
  Actions actions;
  for (std::uint32_t f = 100; f < 104; ++f) actions.frames.push_back(sampleFrame(f, f == 103 ? 5 : 0));
  Actions full;
  for (std::uint32_t f = 0; f < kMaxBatch; ++f) full.frames.push_back(sampleFrame(1000 + f, kMaxPredicted));
  Snapshot snapshot;
  snapshot.frame = 977;
  for (int i = 0; i < 600; ++i) snapshot.state.push_back(static_cast<std::uint8_t>(i * 7));
  return {
      {"01_hello", hello},
      {"02_welcome", welcome},
      {"03_refuse", Refuse{"this match already has two players; try 'kumite spectate'"}},
      {"04_actions", actions},
      {"04_actions_full", full},
      {"05_ack", Ack{123456}},
      {"06_state_hash", StateHash{300, 0x8badf00ddeadbeefull}},
      {"07_snapshot", snapshot},
      {"08_ping", Ping{7, 1'700'000'000'000'000ull}},
      {"09_pong", Pong{7, 1'700'000'000'000'000ull}},
      {"10_control", Control{450, 0.25f, false}},
      {"11_bye", Bye{ByeCode::MatchOver, "good match"}},
      {"12_stream", Stream{StreamEncoding::Deflate, {0x78, 0xda, 1, 2, 3, 250, 251}}},
      {"13_stream_ack", StreamAck{9000, true}},
      {"14_audience", Audience{16, 2000}},
  };
}

std::vector<std::uint8_t> bytesOf(const Message& m) { return encode(m); }

// A copy of `b` with the byte at `at` replaced.
std::vector<std::uint8_t> patched(std::vector<std::uint8_t> b, std::size_t at, std::uint8_t v) {
  b.at(at) = v;
  return b;
}

// A copy of `b` with a little-endian value written at `at`.
template <typename T>
std::vector<std::uint8_t> patchedLe(std::vector<std::uint8_t> b, std::size_t at, T v) {
  ByteWriter w;
  w.uint(v);
  for (std::size_t i = 0; i < sizeof(T); ++i) b.at(at + i) = w.bytes()[i];
  return b;
}

std::vector<std::uint8_t> patchedF32(std::vector<std::uint8_t> b, std::size_t at, float v) {
  return patchedLe(std::move(b), at, std::bit_cast<std::uint32_t>(v));
}

std::string refusal(const std::vector<std::uint8_t>& b) {
  try {
    decode(b);
  } catch (const DecodeError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::filesystem::path corpusDir() {
  if (const char* dir = std::getenv("KUMITE_CORPUS_DIR")) return dir;
  return std::filesystem::path(KUMITE_DATA_DIR) / ".." / "tools" / "fuzz" / "corpus";
}

// Offsets in an Actions message of the FrameAction starting at `base` with `k` predictions.
struct FrameOffsets {
  std::size_t base, k;
  std::size_t target(std::size_t i) const { return base + 4 + 2 * i; }
  std::size_t rail() const { return base + 36; }
  std::size_t crouch() const { return base + 38; }
  std::size_t predictedCount() const { return base + 40; }
  std::size_t hud(std::size_t hand) const { return base + 41 + 36 * k + 55 * hand; }
};

}  // namespace

TEST_CASE("every message type round-trips to the same message and the same bytes", "[wire]") {
  for (const auto& [name, m] : samples()) {
    INFO(name);
    const auto b = encode(m);
    const Message back = decode(b);
    CHECK(back.index() == m.index());
    CHECK(back == m);
    CHECK(encode(back) == b);
    CHECK(typeOf(back) == static_cast<MessageType>(b[0]));
  }
}

TEST_CASE("the byte layout is the documented one", "[wire]") {
  const auto s = samples();
  const auto hello = encode(s[0].second);
  REQUIRE(hello.size() >= 7);
  CHECK(std::vector<std::uint8_t>(hello.begin(), hello.begin() + 7) == std::vector<std::uint8_t>{1, 'K', 'M', 'T', 'E', 4, 0});
  CHECK(hello.size() == 34 + std::get<Hello>(s[0].second).name.size());
  CHECK(encode(Welcome{}).size() == 26);
  CHECK(encode(Ack{5}) == std::vector<std::uint8_t>{5, 5, 0, 0, 0});
  CHECK(encode(StateHash{}).size() == 13);
  CHECK(encode(Ping{}).size() == 13);
  CHECK(encode(Pong{}).size() == 13);
  CHECK(encode(Control{}).size() == 10);
  CHECK(encode(Refuse{"ab"}) == std::vector<std::uint8_t>{3, 2, 0, 'a', 'b'});
  CHECK(encode(Bye{ByeCode::Desync, ""}) == std::vector<std::uint8_t>{11, 3, 0, 0});
  CHECK(encode(Snapshot{1, {9}}) == std::vector<std::uint8_t>{7, 1, 0, 0, 0, 1, 0, 0, 0, 9});
  CHECK(encode(s[4].second).size() == 2 + kMaxBatch * (151 + 36 * kMaxPredicted));
  CHECK(encode(s[4].second).size() == 14050);

  // One FrameAction, field by field.
  Actions a;
  a.frames.push_back(sampleFrame(0x01020304, 1));
  const auto b = encode(a);
  const FrameOffsets at{2, 1};
  CHECK(b[1] == 1);
  CHECK(b[2] == 4);
  CHECK(b[5] == 1);
  CHECK(static_cast<std::int16_t>(b[at.rail()] | b[at.rail() + 1] << 8) == a.frames[0].action.rail);
  CHECK(static_cast<std::int16_t>(b[at.crouch()] | b[at.crouch() + 1] << 8) == a.frames[0].action.crouch);
  CHECK(b[at.predictedCount()] == 1);
  CHECK(std::equal(a.frames[0].hud.begin(), a.frames[0].hud.end(), b.begin() + static_cast<std::ptrdiff_t>(at.hud(0))));
  CHECK(b.size() == at.hud(2));
}

TEST_CASE("every truncation of every message type is refused", "[wire]") {
  for (const auto& [name, m] : samples()) {
    const auto b = encode(m);
    for (std::size_t n = 0; n < b.size(); ++n) {
      INFO(name << " cut to " << n << " of " << b.size() << " bytes");
      CHECK_THROWS_AS(decode(std::span(b).first(n)), DecodeError);
    }
  }
}

TEST_CASE("a trailing byte after any message is refused", "[wire]") {
  for (const auto& [name, m] : samples()) {
    INFO(name);
    auto b = encode(m);
    b.push_back(0);
    CHECK_THAT(refusal(b), Catch::Contains("trailing"));
  }
}

TEST_CASE("random byte flips never crash, and whatever decodes re-encodes to the same bytes", "[wire]") {
  std::uint64_t state = 0x5eed;
  const auto next = [&] {  // SplitMix64
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  int accepted = 0, refused = 0;
  for (const auto& [name, m] : samples()) {
    const auto original = encode(m);
    for (int iter = 0; iter < 3000; ++iter) {
      auto b = original;
      const int flips = 1 + static_cast<int>(next() % 3);
      for (int f = 0; f < flips; ++f) b[next() % b.size()] ^= static_cast<std::uint8_t>(1 + next() % 255);
      try {
        const Message back = decode(b);
        ++accepted;
        if (encode(back) != b) FAIL(name << ": decoded a corrupted packet that does not re-encode to itself");
      } catch (const DecodeError&) {
        ++refused;
      }
    }
  }
  for (int iter = 0; iter < 20000; ++iter) {  // noise of every length, with a valid type byte
    std::vector<std::uint8_t> b(1 + next() % 64);
    for (auto& x : b) x = static_cast<std::uint8_t>(next());
    b[0] = static_cast<std::uint8_t>(1 + next() % 11);
    try {
      encode(decode(b));
      ++accepted;
    } catch (const DecodeError&) {
      ++refused;
    }
  }
  CHECK(refused > 0);
  CHECK(accepted > 0);  // flips in free fields (hashes, seeds, frames) are valid messages
}

TEST_CASE("packets that are not one message are refused with the reason", "[wire]") {
  CHECK_THAT(refusal({}), Catch::Contains("empty"));
  CHECK_THAT(refusal({0}), Catch::Contains("unknown message type 0"));
  CHECK_THAT(refusal({15, 0, 0}), Catch::Contains("unknown message type 15"));
  CHECK_THAT(refusal({255}), Catch::Contains("unknown message type 255"));
  std::vector<std::uint8_t> huge(kMaxPacketBytes + 1, 0);
  huge[0] = 7;
  CHECK_THAT(refusal(huge), Catch::Contains("more than the limit of 65536"));
  CHECK_THAT(refusal({5, 1, 2}), Catch::Contains("Ack message: truncated"));
}

TEST_CASE("bad Hello fields are refused with the reason", "[wire]") {
  const auto b = encode(samples()[0].second);
  CHECK_THAT(refusal(patched(b, 1, 'X')), Catch::Contains("bad magic"));
  CHECK_THAT(refusal(patchedLe<std::uint16_t>(b, 5, 1)), Catch::Contains("protocol version 1, this program speaks version 4"));
  // A peer of the build before the crouch (protocol 3) is told the same way.
  CHECK_THAT(refusal(patchedLe<std::uint16_t>(b, 5, 3)), Catch::Contains("protocol version 3, this program speaks version 4"));
  CHECK_THAT(refusal(patched(b, 15, 2)), Catch::Contains("role 2"));

  const auto withName = [](const std::string& name) {
    Hello h;
    h.name = "x";
    auto bytes = encode(h);
    ByteWriter w;
    w.raw(std::span(bytes).first(16));
    w.u16(static_cast<std::uint16_t>(name.size()));
    w.raw(std::span(reinterpret_cast<const std::uint8_t*>(name.data()), name.size()));
    w.u64(0);
    w.f64(0);
    return w.take();
  };
  CHECK(std::get<Hello>(decode(withName(std::string(32, 'a')))).name == std::string(32, 'a'));
  CHECK(std::get<Hello>(decode(withName(""))).name.empty());
  CHECK_THAT(refusal(withName(std::string(33, 'a'))), Catch::Contains("name: 33 bytes, more than the limit of 32"));
  CHECK_THAT(refusal(withName("bell\a")), Catch::Contains("name: byte 4 is a control or formatting character"));
  CHECK_THAT(refusal(withName("esc\x1b[2J")), Catch::Contains("control"));
  CHECK_THAT(refusal(withName("del\x7f")), Catch::Contains("control"));
  CHECK_THAT(refusal(withName("c1\xc2\x85")), Catch::Contains("control"));
  CHECK_THAT(refusal(withName("rtl\xe2\x80\xae")), Catch::Contains("formatting"));
  CHECK_THAT(refusal(withName("bad\xff")), Catch::Contains("name: byte 3 is not valid UTF-8"));
  CHECK_THAT(refusal(withName("over\xc0\xaf")), Catch::Contains("not valid UTF-8"));      // overlong '/'
  CHECK_THAT(refusal(withName("surr\xed\xa0\x80")), Catch::Contains("not valid UTF-8"));  // U+D800
  CHECK_THAT(refusal(withName("cut\xe6\x97")), Catch::Contains("not valid UTF-8"));
  CHECK_THAT(refusal(withName("big\xf4\x90\x80\x80")), Catch::Contains("not valid UTF-8"));  // above U+10FFFF

  const std::size_t distance_at = b.size() - 8;
  CHECK_THAT(refusal(patchedLe(b, distance_at, std::bit_cast<std::uint64_t>(std::numeric_limits<double>::quiet_NaN()))),
             Catch::Contains("start_distance: not a finite number"));
  CHECK_THAT(refusal(patchedLe(b, distance_at, std::bit_cast<std::uint64_t>(-1.0))), Catch::Contains("start_distance"));
  CHECK_THAT(refusal(patchedLe(b, distance_at, std::bit_cast<std::uint64_t>(11.0))), Catch::Contains("outside [0, 10]"));
}

TEST_CASE("bad Welcome, Control and Bye fields are refused with the reason", "[wire]") {
  const auto w = encode(samples()[1].second);
  CHECK_THAT(refusal(patched(w, 1, 2)), Catch::Contains("fighter: 2"));
  CHECK(std::get<Welcome>(decode(patched(w, 1, kSpectatorSeat))).fighter == kSpectatorSeat);
  CHECK_THAT(refusal(patched(w, 18, 31)), Catch::Contains("input_delay: 31 frames"));
  CHECK_THAT(refusal(patchedLe<std::uint16_t>(w, 19, 0)), Catch::Contains("hash_interval"));
  CHECK_THAT(refusal(patchedF32(w, 21, 0.1f)), Catch::Contains("game_speed"));
  CHECK_THAT(refusal(patchedF32(w, 21, 1.5f)), Catch::Contains("outside [0.12, 1.0]"));
  CHECK_THAT(refusal(patchedF32(w, 21, std::numeric_limits<float>::infinity())), Catch::Contains("game_speed: not a finite"));
  CHECK_THAT(refusal(patched(w, 25, 2)), Catch::Contains("paused: 2 is not a boolean"));

  const auto c = encode(Control{1, 1.0f, true});
  CHECK(std::get<Control>(decode(patchedF32(c, 5, kMinGameSpeed))).game_speed == kMinGameSpeed);
  CHECK_THAT(refusal(patchedF32(c, 5, 0.11f)), Catch::Contains("game_speed"));
  CHECK_THAT(refusal(patchedF32(c, 5, std::numeric_limits<float>::quiet_NaN())), Catch::Contains("not a finite"));
  CHECK_THAT(refusal(patched(c, 9, 7)), Catch::Contains("paused"));

  const auto bye = encode(Bye{ByeCode::Quit, "bye"});
  CHECK_THAT(refusal(patched(bye, 1, 4)), Catch::Contains("reason code 4"));
  ByteWriter long_reason;
  long_reason.u8(11);
  long_reason.u8(0);
  long_reason.str(std::string(201, 'r'));
  CHECK_THAT(refusal(long_reason.take()), Catch::Contains("reason: 201 bytes, more than the limit of 200"));
  ByteWriter refuse;
  refuse.u8(3);
  refuse.str("line\nbreak");
  CHECK_THAT(refusal(refuse.take()), Catch::Contains("Refuse message: reason: byte 4 is a control"));
}

TEST_CASE("bad Actions fields are refused with the reason", "[wire]") {
  Actions a;
  a.frames = {sampleFrame(10, 2), sampleFrame(11, 0)};
  const auto b = encode(a);
  const FrameOffsets f0{2, 2};
  const FrameOffsets f1{f0.hud(2), 0};
  REQUIRE(decode(b) == Message(a));

  CHECK_THAT(refusal(patched(b, 1, 0)), Catch::Contains("0 frames in a batch"));
  CHECK_THAT(refusal(patched(b, 1, 33)), Catch::Contains("33 frames in a batch (must be 1 to 32)"));
  CHECK_THAT(refusal(patched(b, f0.predictedCount(), 9)), Catch::Contains("9 predicted actions, more than 8"));
  CHECK_THAT(refusal(patchedLe<std::int16_t>(b, f0.rail(), 1001)), Catch::Contains("action.rail: 1001 is outside ±1000"));
  CHECK_THAT(refusal(patchedLe<std::int16_t>(b, f1.rail(), -1001)), Catch::Contains("frames[1] (frame 11).action.rail"));
  CHECK_THAT(refusal(patchedLe<std::int16_t>(b, f0.target(5), -32768)), Catch::Contains("target[5]: -32768"));
  CHECK_THAT(refusal(patchedLe<std::int16_t>(b, f0.crouch(), 1001)), Catch::Contains("action.crouch: 1001 is outside ±1000"));
  CHECK_THAT(refusal(patchedLe<std::int16_t>(b, f0.base + 41 + 36 + 32, 2000)), Catch::Contains("predicted[1].rail"));
  CHECK_THAT(refusal(patchedLe<std::int16_t>(b, f0.base + 41 + 36 + 34, -2000)), Catch::Contains("predicted[1].crouch"));
  CHECK_THAT(refusal(patchedLe<std::uint32_t>(b, f1.base, 13)), Catch::Contains("frames must be consecutive"));
  CHECK_THAT(refusal(patchedLe<std::uint32_t>(b, f1.base, 10)), Catch::Contains("consecutive"));
  // The HUD bytes are the game layer's to judge (hud_tasks_test.cpp): any value passes here.
  CHECK(decode(patched(b, f0.hud(0), 0xff)).index() == Message(a).index());

  Actions wrap;
  wrap.frames = {sampleFrame(0xffffffffu, 0), sampleFrame(0, 0)};
  CHECK_THROWS_AS(encode(wrap), std::invalid_argument);
}

TEST_CASE("bad Stream, StreamAck and Audience fields are refused with the reason", "[wire]") {
  const auto b = encode(Stream{StreamEncoding::Plain, {1, 2, 3}});
  CHECK_THAT(refusal(patched(b, 1, 2)), Catch::Contains("encoding 2 is neither plain (0) nor deflate (1)"));
  CHECK_THAT(refusal(patchedLe<std::uint32_t>(b, 2, 0)), Catch::Contains("payload of 0 bytes"));
  CHECK_THAT(refusal(patchedLe<std::uint32_t>(b, 2, 4)), Catch::Contains("truncated"));
  CHECK_THROWS_AS(encode(Stream{StreamEncoding::Plain, {}}), std::invalid_argument);
  CHECK_THROWS_AS(encode(Stream{StreamEncoding::Plain, std::vector<std::uint8_t>(kMaxStreamPayloadBytes + 1, 0)}),
                  std::invalid_argument);
  CHECK_THAT(refusal(patched(encode(StreamAck{5, false}), 5, 2)), Catch::Contains("resync: 2 is not a boolean"));
  const auto a = encode(Audience{3, 0});
  CHECK(a.size() == 7);
  CHECK_THAT(refusal(std::vector<std::uint8_t>(a.begin(), a.end() - 1)), Catch::Contains("truncated"));
}

TEST_CASE("bad Snapshot lengths are refused with the reason", "[wire]") {
  CHECK_THAT(refusal(patchedLe<std::uint32_t>(encode(Snapshot{1, {1, 2}}), 5, 0)), Catch::Contains("state of 0 bytes"));
  ByteWriter w;
  w.u8(7);
  w.u32(1);
  w.u32(kMaxSnapshotBytes + 1);
  w.raw(std::vector<std::uint8_t>(kMaxSnapshotBytes + 1, 0));
  CHECK_THAT(refusal(w.take()), Catch::Contains("state of 16385 bytes (must be 1 to 16384)"));
  ByteWriter lie;  // a length far beyond the packet
  lie.u8(7);
  lie.u32(1);
  lie.u32(16000);
  lie.u8(0);
  CHECK_THAT(refusal(lie.take()), Catch::Contains("truncated"));
  const Snapshot largest{1, std::vector<std::uint8_t>(kMaxSnapshotBytes, 3)};
  CHECK(std::get<Snapshot>(decode(encode(largest))) == largest);
}

TEST_CASE("encode refuses what decode would refuse", "[wire]") {
  Hello h;
  h.name = std::string(33, 'n');
  CHECK_THROWS_AS(encode(h), std::invalid_argument);
  h.name = "ok";
  h.version = 1;
  CHECK_THROWS_AS(encode(h), std::invalid_argument);
  CHECK_THROWS_AS(encode(Refuse{std::string(201, 'r')}), std::invalid_argument);
  CHECK_THROWS_AS(encode(Refuse{"tab\there"}), std::invalid_argument);
  CHECK_THROWS_AS(encode(Actions{}), std::invalid_argument);
  Actions too_many;
  for (std::uint32_t f = 0; f <= kMaxBatch; ++f) too_many.frames.push_back(sampleFrame(f + 5, 0));
  CHECK_THROWS_AS(encode(too_many), std::invalid_argument);
  Actions bad_rail;
  bad_rail.frames = {sampleFrame(5, 0)};
  bad_rail.frames[0].action.rail = 1001;
  CHECK_THROWS_WITH(encode(bad_rail), Catch::Contains("rail"));
  Actions many_predicted;
  many_predicted.frames = {sampleFrame(5, 9)};
  CHECK_THROWS_WITH(encode(many_predicted), Catch::Contains("9 predicted actions"));
  CHECK_THROWS_AS(encode(Control{0, 0.0f, false}), std::invalid_argument);
  CHECK_THROWS_AS(encode(Snapshot{0, {}}), std::invalid_argument);
  Welcome w;
  w.fighter = 3;
  CHECK_THROWS_AS(encode(w), std::invalid_argument);
}

TEST_CASE("the committed fuzz corpus is the current encoding of the samples", "[wire]") {
  for (const auto& [name, m] : samples()) {
    const auto path = corpusDir() / (name + ".bin");
    INFO(path.string() << " (regenerate: net_tests \"[.corpus]\")");
    std::ifstream in(path, std::ios::binary);
    REQUIRE(in);
    const std::vector<std::uint8_t> file{std::istreambuf_iterator<char>(in), {}};
    CHECK(file == encode(m));
  }
}

TEST_CASE("regenerate the fuzz corpus", "[.corpus]") {
  std::filesystem::create_directories(corpusDir());
  for (const auto& [name, m] : samples()) {
    const auto b = bytesOf(m);
    std::ofstream out(corpusDir() / (name + ".bin"), std::ios::binary);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    REQUIRE(out);
  }
}
