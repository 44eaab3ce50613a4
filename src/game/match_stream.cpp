// Encoding and validating decoding of match stream entries. As in net/wire.cpp, each entry
// has a write, a read and a problem() function: read() checks only the framing (kinds,
// counts, lengths, booleans, finite floats) before anything is allocated from a count the
// sender chose, and problem() holds the value rules once, so encode refuses exactly what
// decode refuses.

#include "game/match_stream.h"

#include <bit>
#include <cmath>
#include <stdexcept>

#include "game/hud_tasks.h"
#include "kumite/sim/bytes.h"
#include "net/wire.h"

namespace kumite {
namespace {

constexpr std::uint8_t kMaxRecordEnd = static_cast<std::uint8_t>(RecordEnd::ProtocolError);
constexpr std::uint8_t kMaxInputDelay = 30;
constexpr double kMaxStartDistance = 10.0;
constexpr float kMinGameSpeed = 0.12f;
constexpr float kMaxGameSpeed = 1.0f;
constexpr int kMaxTarget = 32767;  // what quantizeTarget produces

std::string num(std::uint64_t v) { return std::to_string(v); }

// --- field helpers ---

void writeF32(ByteWriter& w, float v) { w.u32(std::bit_cast<std::uint32_t>(v)); }

float readF32(ByteReader& r, const char* field) {
  const float v = std::bit_cast<float>(r.u32());
  if (!std::isfinite(v)) r.fail(std::string(field) + ": not a finite number");
  return v;
}

double readF64(ByteReader& r, const char* field) {
  const double v = std::bit_cast<double>(r.u64());
  if (!std::isfinite(v)) r.fail(std::string(field) + ": not a finite number");
  return v;
}

bool readBool(ByteReader& r, const char* field) {
  const std::uint8_t v = r.u8();
  if (v > 1) r.fail(std::string(field) + ": " + num(v) + " is not a boolean (0 or 1)");
  return v == 1;
}

std::string readText(ByteReader& r, const char* field, std::size_t max_bytes) {
  const std::size_t n = r.u16();
  if (n > max_bytes) r.fail(std::string(field) + ": " + num(n) + " bytes, more than the limit of " + num(max_bytes));
  const auto b = r.raw(n);
  return std::string(b.begin(), b.end());
}

std::string textRule(const std::string& field, const std::string& s, std::size_t max_bytes) {
  const std::string p = net::textProblem(s, max_bytes);
  return p.empty() ? p : field + ": " + p;
}

std::string speedRule(float speed) {
  if (!std::isfinite(speed)) return "game_speed: not a finite number";
  if (speed < kMinGameSpeed || speed > kMaxGameSpeed) return "game_speed: " + std::to_string(speed) + " is outside [0.12, 1.0]";
  return {};
}

std::string actionRule(const Action& a, const std::string& where) {
  for (std::size_t i = 0; i < a.target.size(); ++i)
    if (a.target[i] < -kMaxTarget) return where + ".target[" + num(i) + "]: -32768 is outside ±32767";
  if (a.rail < -Action::kRailScale || a.rail > Action::kRailScale)
    return where + ".rail: " + std::to_string(a.rail) + " is outside ±" + std::to_string(Action::kRailScale);
  if (a.crouch < -Action::kCrouchScale || a.crouch > Action::kCrouchScale)
    return where + ".crouch: " + std::to_string(a.crouch) + " is outside ±" + std::to_string(Action::kCrouchScale);
  return {};
}

void writeTask(ByteWriter& w, const Task& t) {
  w.u8(static_cast<std::uint8_t>(t.kind));
  w.u8(static_cast<std::uint8_t>(t.target));
  for (int i = 0; i < 3; ++i) w.f64(t.position[i]);
  w.u32(t.start_frame);
  writePunchPath(w, t.path);
}

Task readTask(ByteReader& r) {
  Task t;
  const std::uint8_t kind = r.u8();
  if (kind > static_cast<std::uint8_t>(TaskKind::Punch)) r.fail("task kind " + num(kind) + " is not Null, Move or Punch");
  t.kind = static_cast<TaskKind>(kind);
  const std::uint8_t target = r.u8();
  if (target > static_cast<std::uint8_t>(HitTarget::Chest)) r.fail("task target " + num(target) + " is not None, Head or Chest");
  t.target = static_cast<HitTarget>(target);
  for (int i = 0; i < 3; ++i) t.position[i] = readF64(r, "task position");
  t.start_frame = r.u32();
  t.path = readPunchPath(r, "task");
  return t;
}

std::string taskRule(const Task& t, const std::string& where) {
  if (static_cast<std::uint8_t>(t.kind) > static_cast<std::uint8_t>(TaskKind::Punch)) return where + ".kind: out of range";
  if (static_cast<std::uint8_t>(t.target) > static_cast<std::uint8_t>(HitTarget::Chest)) return where + ".target: out of range";
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(t.position[i]) <= kMaxStreamTaskPosition)) return where + ".position: not a finite number within ±100 m";
  if (t.kind == TaskKind::Punch && t.target == HitTarget::None) return where + ": a Punch needs a target (Head or Chest)";
  if (t.kind != TaskKind::Punch && t.target != HitTarget::None) return where + ": only a Punch has a target";
  if (auto p = punchPathProblem(t); !p.empty()) return where + ": " + p;
  return {};
}

// --- one write/read/problem triple per entry ---

void write(ByteWriter& w, const StreamHeader& e) {
  w.u32(kStreamMagic);
  w.u16(kStreamVersion);
  w.str(e.program_version);
  w.u64(e.model_hash);
  w.u64(e.seed);
  w.f64(e.start_distance);
  for (const auto& n : e.names) w.str(n);
  w.u16(e.hash_interval);
  w.u8(e.input_delay);
  writeF32(w, e.game_speed);
  w.u8(e.paused ? 1 : 0);
}

void read(ByteReader& r, StreamHeader& e) {
  if (r.u32() != kStreamMagic) r.fail("not a Kumite match stream (bad magic)");
  e.version = r.u16();
  if (e.version < kStreamVersion)
    r.fail("match stream version " + num(e.version) +
           " was written by an earlier Kumite (its actions have no crouch command, its states are of an older layout); "
           "this program reads version " +
           num(kStreamVersion) + " only");
  if (e.version != kStreamVersion)
    r.fail("match stream version " + num(e.version) + ", this program reads version " + num(kStreamVersion));
  e.program_version = readText(r, "program_version", kMaxStreamProgramBytes);
  e.model_hash = r.u64();
  e.seed = r.u64();
  e.start_distance = readF64(r, "start_distance");
  for (auto& n : e.names) n = readText(r, "name", kMaxStreamNameBytes);
  e.hash_interval = r.u16();
  e.input_delay = r.u8();
  e.game_speed = readF32(r, "game_speed");
  e.paused = readBool(r, "paused");
}

std::string problem(const StreamHeader& e) {
  if (auto p = textRule("program_version", e.program_version, kMaxStreamProgramBytes); !p.empty()) return p;
  if (!(e.start_distance >= 0 && e.start_distance <= kMaxStartDistance))
    return "start_distance: " + std::to_string(e.start_distance) + " m is outside [0, 10]";
  for (std::size_t i = 0; i < e.names.size(); ++i)
    if (auto p = textRule("names[" + num(i) + "]", e.names[i], kMaxStreamNameBytes); !p.empty()) return p;
  if (e.hash_interval == 0) return "hash_interval: must be at least 1";
  if (e.input_delay > kMaxInputDelay) return "input_delay: " + num(e.input_delay) + " frames is more than 30";
  return speedRule(e.game_speed);
}

void write(ByteWriter& w, const StreamSnapshot& e) {
  w.u32(e.frame);
  w.u32(static_cast<std::uint32_t>(e.state.size()));
  w.raw(e.state);
}

void read(ByteReader& r, StreamSnapshot& e) {
  e.frame = r.u32();
  const std::uint32_t n = r.u32();
  if (n == 0 || n > kMaxStreamSnapshotBytes) r.fail("state length " + num(n) + " is outside 1.." + num(kMaxStreamSnapshotBytes));
  const auto b = r.raw(n);
  e.state.assign(b.begin(), b.end());
}

std::string problem(const StreamSnapshot& e) {
  if (e.state.empty() || e.state.size() > kMaxStreamSnapshotBytes)
    return "state: " + num(e.state.size()) + " bytes is outside 1.." + num(kMaxStreamSnapshotBytes);
  // "KMST", the first bytes of MatchState::toBytes: catches a payload of the wrong kind early.
  if (e.state.size() < 4 || e.state[0] != 'K' || e.state[1] != 'M' || e.state[2] != 'S' || e.state[3] != 'T')
    return "state: not MatchState bytes (bad magic)";
  return {};
}

void write(ByteWriter& w, const StreamFrames& e) {
  w.u32(e.first_frame);
  w.u16(static_cast<std::uint16_t>(e.frames.size()));
  for (std::size_t k = 0; k < e.frames.size(); ++k) {
    const StreamFrame& f = e.frames[k];
    for (const Action& a : f.actions) writeAction(w, a);
    const bool tasks = k == 0 || f.tasks != e.frames[k - 1].tasks;
    w.u8(tasks ? 1 : 0);
    if (tasks)
      for (const FighterTasks& ft : f.tasks)
        for (const Task& t : ft) writeTask(w, t);
  }
}

void read(ByteReader& r, StreamFrames& e) {
  e.first_frame = r.u32();
  const std::size_t count = r.u16();
  if (count == 0 || count > kMaxStreamBatch) r.fail("frame count " + num(count) + " is outside 1.." + num(kMaxStreamBatch));
  e.frames.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    StreamFrame& f = e.frames[k];
    for (Action& a : f.actions) a = readAction(r);
    const bool tasks = readBool(r, "tasks flag");
    if (k == 0 && !tasks) r.fail("frame 0 of a batch must carry the tasks");
    if (tasks) {
      for (FighterTasks& ft : f.tasks)
        for (Task& t : ft) t = readTask(r);
      if (k > 0 && f.tasks == e.frames[k - 1].tasks)
        r.fail("frame " + num(k) + " repeats unchanged tasks (not the canonical encoding)");
    } else {
      f.tasks = e.frames[k - 1].tasks;
    }
  }
}

std::string problem(const StreamFrames& e) {
  if (e.frames.empty() || e.frames.size() > kMaxStreamBatch)
    return "frames: " + num(e.frames.size()) + " frames is outside 1.." + num(kMaxStreamBatch);
  if (static_cast<std::uint64_t>(e.first_frame) + e.frames.size() > 0xffffffffull)
    return "frames: frame numbers run past 4294967295";
  for (std::size_t k = 0; k < e.frames.size(); ++k) {
    const std::string where = "frames[" + num(k) + "]";
    for (std::size_t i = 0; i < 2; ++i) {
      if (auto p = actionRule(e.frames[k].actions[i], where + ".actions[" + num(i) + "]"); !p.empty()) return p;
      for (std::size_t h = 0; h < 2; ++h)
        if (auto p = taskRule(e.frames[k].tasks[i][h], where + ".tasks[" + num(i) + "][" + num(h) + "]"); !p.empty()) return p;
    }
  }
  return {};
}

void write(ByteWriter& w, const StreamControl& e) {
  w.u32(e.frame);
  writeF32(w, e.game_speed);
  w.u8(e.paused ? 1 : 0);
}

void read(ByteReader& r, StreamControl& e) {
  e.frame = r.u32();
  e.game_speed = readF32(r, "game_speed");
  e.paused = readBool(r, "paused");
}

std::string problem(const StreamControl& e) { return speedRule(e.game_speed); }

void write(ByteWriter& w, const StreamHash& e) {
  w.u32(e.frame);
  w.u64(e.hash);
}

void read(ByteReader& r, StreamHash& e) {
  e.frame = r.u32();
  e.hash = r.u64();
}

std::string problem(const StreamHash&) { return {}; }

void write(ByteWriter& w, const StreamDesync& e) {
  w.u32(e.frame);
  w.str(e.text);
}

void read(ByteReader& r, StreamDesync& e) {
  e.frame = r.u32();
  e.text = readText(r, "text", kMaxStreamTextBytes);
}

std::string problem(const StreamDesync& e) { return textRule("text", e.text, kMaxStreamTextBytes); }

void write(ByteWriter& w, const StreamEnd& e) {
  w.u32(e.final_frame);
  w.u64(e.final_hash);
  w.i32(e.score[0]);
  w.i32(e.score[1]);
  w.u8(static_cast<std::uint8_t>(e.result));
  w.u8(static_cast<std::uint8_t>(e.end));
  w.u8(e.agreed ? 1 : 0);
  w.str(e.reason);
}

void read(ByteReader& r, StreamEnd& e) {
  e.final_frame = r.u32();
  e.final_hash = r.u64();
  e.score[0] = r.i32();
  e.score[1] = r.i32();
  const std::uint8_t result = r.u8();
  if (result > static_cast<std::uint8_t>(MatchResult::Draw)) r.fail("result " + num(result) + " is out of range");
  e.result = static_cast<MatchResult>(result);
  const std::uint8_t end = r.u8();
  if (end > kMaxRecordEnd) r.fail("end " + num(end) + " is out of range");
  e.end = static_cast<RecordEnd>(end);
  e.agreed = readBool(r, "agreed");
  e.reason = readText(r, "reason", kMaxStreamTextBytes);
}

std::string problem(const StreamEnd& e) {
  if (static_cast<std::uint8_t>(e.result) > static_cast<std::uint8_t>(MatchResult::Draw)) return "result: out of range";
  if (static_cast<std::uint8_t>(e.end) > kMaxRecordEnd) return "end: out of range";
  if (e.score[0] < 0 || e.score[1] < 0) return "score: negative";
  return textRule("reason", e.reason, kMaxStreamTextBytes);
}

template <typename T>
std::string_view nameOf() {
  return streamKindName(T::kKind);
}

template <typename T>
StreamEntry readEntry(ByteReader& r) {
  T e;
  read(r, e);
  r.expectEnd();
  if (const std::string p = problem(e); !p.empty()) r.fail(p);
  return e;
}

}  // namespace

std::string_view streamKindName(StreamKind kind) {
  switch (kind) {
    case StreamKind::Header: return "header";
    case StreamKind::Snapshot: return "snapshot";
    case StreamKind::Frames: return "frames";
    case StreamKind::Control: return "control";
    case StreamKind::Hash: return "hash";
    case StreamKind::Desync: return "desync";
    case StreamKind::End: return "end";
  }
  return "unknown";
}

StreamKind kindOf(const StreamEntry& entry) {
  return std::visit([](const auto& e) { return std::decay_t<decltype(e)>::kKind; }, entry);
}

std::uint32_t frameOf(const StreamEntry& entry) {
  return std::visit(
      [](const auto& e) -> std::uint32_t {
        using T = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<T, StreamHeader>)
          return 0;
        else if constexpr (std::is_same_v<T, StreamFrames>)
          return e.first_frame;
        else if constexpr (std::is_same_v<T, StreamEnd>)
          return e.final_frame;
        else
          return e.frame;
      },
      entry);
}

std::vector<std::uint8_t> encodeStreamEntry(const StreamEntry& entry) {
  return std::visit(
      [](const auto& e) {
        using T = std::decay_t<decltype(e)>;
        if (const std::string p = problem(e); !p.empty())
          throw std::invalid_argument("cannot encode a match stream " + std::string(nameOf<T>()) + " entry: " + p);
        ByteWriter w;
        w.u8(static_cast<std::uint8_t>(T::kKind));
        write(w, e);
        if (w.bytes().size() > kMaxStreamEntryBytes)
          throw std::invalid_argument("cannot encode a match stream " + std::string(nameOf<T>()) +
                                      " entry: " + num(w.bytes().size()) + " bytes, more than " + num(kMaxStreamEntryBytes));
        return w.take();
      },
      entry);
}

StreamEntry decodeStreamEntry(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) throw DecodeError("match stream entry: empty");
  if (bytes.size() > kMaxStreamEntryBytes)
    throw DecodeError("match stream entry: " + num(bytes.size()) + " bytes, more than the limit of " + num(kMaxStreamEntryBytes));
  const auto kind = static_cast<StreamKind>(bytes[0]);
  const std::string_view name = streamKindName(kind);
  if (name == "unknown") throw DecodeError("match stream entry: unknown kind " + num(bytes[0]));
  ByteReader r(bytes.subspan(1), "match stream " + std::string(name) + " entry");
  switch (kind) {
    case StreamKind::Header: return readEntry<StreamHeader>(r);
    case StreamKind::Snapshot: return readEntry<StreamSnapshot>(r);
    case StreamKind::Frames: return readEntry<StreamFrames>(r);
    case StreamKind::Control: return readEntry<StreamControl>(r);
    case StreamKind::Hash: return readEntry<StreamHash>(r);
    case StreamKind::Desync: return readEntry<StreamDesync>(r);
    case StreamKind::End: return readEntry<StreamEnd>(r);
  }
  throw DecodeError("match stream entry: unknown kind " + num(bytes[0]));
}

}  // namespace kumite
