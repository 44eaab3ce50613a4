#include "game/match_record.h"

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "kumite/sim/bytes.h"

namespace kumite {
namespace {

constexpr std::size_t kMaxText = 4096;
// Counts are checked against what the remaining bytes could hold before anything is
// allocated: a corrupted count cannot ask for gigabytes.
// Version 1 is frozen at the action of its day: 16 targets and the rail command, no crouch.
constexpr std::size_t kV1ActionBytes = 2 * (kActuatedDof + 1);

void writeV1Action(ByteWriter& w, const Action& a) {
  if (a.crouch != 0) throw std::invalid_argument("a version-1 match record cannot hold a crouch command");
  for (std::int16_t t : a.target) w.i16(t);
  w.i16(a.rail);
}

Action readV1Action(ByteReader& r) {
  Action a;
  for (auto& t : a.target) t = r.i16();
  a.rail = r.i16();
  return a;
}

std::uint32_t readCount(ByteReader& r, std::size_t min_bytes_each, const char* what) {
  const std::uint32_t n = r.u32();
  if (static_cast<std::uint64_t>(n) * min_bytes_each > r.remaining())
    r.fail(std::string(what) + ": count " + std::to_string(n) + " does not fit in the " + std::to_string(r.remaining()) +
           " bytes left");
  return n;
}

}  // namespace

const char* recordEndName(RecordEnd end) {
  switch (end) {
    case RecordEnd::MatchOver: return "match_over";
    case RecordEnd::FrameLimit: return "frame_limit";
    case RecordEnd::Quit: return "quit";
    case RecordEnd::PeerLost: return "peer_lost";
    case RecordEnd::ProtocolError: return "protocol_error";
  }
  return "?";
}

std::vector<std::uint8_t> MatchRecord::toBytes() const {
  ByteWriter w;
  w.u32(kMagic);
  w.u16(kVersion);
  w.u64(model_hash);
  w.u64(simulation_hash);
  w.u64(seed);
  w.f64(start_distance);
  w.u8(local_fighter);
  for (const auto& n : names) w.str(n.substr(0, kMaxText));
  w.u8(input_delay);
  w.u16(hash_interval);
  w.u32(static_cast<std::uint32_t>(actions.size()));
  for (const auto& pair : actions)
    for (const Action& a : pair) writeV1Action(w, a);
  w.u32(static_cast<std::uint32_t>(checks.size()));
  for (const Check& c : checks) {
    w.u32(c.frame);
    w.u64(c.own);
    w.u64(c.peer);
    w.u8(c.kind);
  }
  w.u32(static_cast<std::uint32_t>(desyncs.size()));
  for (const Desync& d : desyncs) {
    w.u32(d.frame);
    w.str(d.text.substr(0, kMaxText));
  }
  w.u32(final_frame);
  w.u64(final_hash);
  w.i32(score[0]);
  w.i32(score[1]);
  w.u8(static_cast<std::uint8_t>(result));
  w.u8(static_cast<std::uint8_t>(end));
  w.u8(agreed ? 1 : 0);
  w.str(reason.substr(0, kMaxText));
  return w.take();
}

MatchRecord MatchRecord::fromBytes(std::span<const std::uint8_t> bytes) {
  ByteReader r(bytes, "match record");
  if (r.u32() != kMagic) r.fail("not a Kumite match record (bad magic)");
  if (const std::uint16_t v = r.u16(); v != kVersion)
    r.fail("version " + std::to_string(v) + ", this program reads version " + std::to_string(kVersion));
  MatchRecord m;
  m.model_hash = r.u64();
  m.simulation_hash = r.u64();
  m.seed = r.u64();
  m.start_distance = r.f64();
  m.local_fighter = r.u8();
  if (m.local_fighter > 1) r.fail("local fighter " + std::to_string(m.local_fighter) + " is not 0 or 1");
  for (auto& n : m.names) n = r.str(kMaxText);
  m.input_delay = r.u8();
  m.hash_interval = r.u16();
  const std::uint32_t frames = readCount(r, 2 * kV1ActionBytes, "actions");
  m.actions.resize(frames);
  for (auto& pair : m.actions)
    for (Action& a : pair) a = readV1Action(r);
  const std::uint32_t checks = readCount(r, 21, "checks");
  m.checks.resize(checks);
  for (Check& c : m.checks) {
    c.frame = r.u32();
    c.own = r.u64();
    c.peer = r.u64();
    c.kind = r.u8();
    if (c.kind > 2) r.fail("hash check kind " + std::to_string(c.kind) + " is out of range");
  }
  const std::uint32_t desyncs = readCount(r, 6, "desyncs");
  m.desyncs.resize(desyncs);
  for (Desync& d : m.desyncs) {
    d.frame = r.u32();
    d.text = r.str(kMaxText);
  }
  m.final_frame = r.u32();
  m.final_hash = r.u64();
  m.score[0] = r.i32();
  m.score[1] = r.i32();
  const std::uint8_t result = r.u8();
  if (result > static_cast<std::uint8_t>(MatchResult::Draw)) r.fail("result " + std::to_string(result) + " is out of range");
  m.result = static_cast<MatchResult>(result);
  const std::uint8_t end = r.u8();
  if (end > static_cast<std::uint8_t>(RecordEnd::ProtocolError)) r.fail("end " + std::to_string(end) + " is out of range");
  m.end = static_cast<RecordEnd>(end);
  const std::uint8_t agreed = r.u8();
  if (agreed > 1) r.fail("agreed must be 0 or 1");
  m.agreed = agreed == 1;
  m.reason = r.str(kMaxText);
  r.expectEnd();
  return m;
}

void MatchRecord::save(const std::filesystem::path& path) const {
  const auto bytes = toBytes();
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("error writing " + path.string());
}

MatchRecord MatchRecord::load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return fromBytes(bytes);
}

}  // namespace kumite
