// Encoding and validating decoding of the wire messages. Each message has a write, a read
// and a problem() function; problem() holds the value rules once, so encode() refuses
// exactly what decode() refuses. Framing rules (magic, version, counts, lengths) are checked
// while reading, before anything is allocated from a count the sender chose.

#include "net/wire.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "kumite/sim/bytes.h"

namespace kumite::net {
namespace {

constexpr int kMaxTarget = 32767;  // what quantizeTarget produces

std::string num(std::uint64_t v) { return std::to_string(v); }

// --- shared field helpers ---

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

void writeText(ByteWriter& w, const std::string& s) { w.str(s); }

std::string readText(ByteReader& r, const char* field, std::size_t max_bytes) {
  const std::size_t n = r.u16();
  if (n > max_bytes) r.fail(std::string(field) + ": " + num(n) + " bytes, more than the limit of " + num(max_bytes));
  const auto b = r.raw(n);
  std::string s(b.begin(), b.end());
  if (const std::string p = textProblem(s, max_bytes); !p.empty()) r.fail(std::string(field) + ": " + p);
  return s;
}

std::string textRule(const char* field, const std::string& s, std::size_t max_bytes) {
  const std::string p = textProblem(s, max_bytes);
  return p.empty() ? p : std::string(field) + ": " + p;
}

std::string speedRule(float speed) {
  if (!std::isfinite(speed)) return "game_speed: not a finite number";
  if (speed < kMinGameSpeed || speed > kMaxGameSpeed) return "game_speed: " + std::to_string(speed) + " is outside [0.12, 1.0]";
  return {};
}

std::string distanceRule(double d) {
  if (!std::isfinite(d)) return "start_distance: not a finite number";
  if (d < 0 || d > kMaxStartDistance) return "start_distance: " + std::to_string(d) + " m is outside [0, 10]";
  return {};
}

// --- Action and its companions ---

std::string actionRule(const Action& a, const std::string& where) {
  for (std::size_t i = 0; i < a.target.size(); ++i)
    if (a.target[i] < -kMaxTarget) return where + ".target[" + num(i) + "]: -32768 is outside ±32767";
  if (a.rail < -Action::kRailScale || a.rail > Action::kRailScale)
    return where + ".rail: " + std::to_string(a.rail) + " is outside ±" + std::to_string(Action::kRailScale);
  if (a.crouch < -Action::kCrouchScale || a.crouch > Action::kCrouchScale)
    return where + ".crouch: " + std::to_string(a.crouch) + " is outside ±" + std::to_string(Action::kCrouchScale);
  return {};
}

// --- one write/read/problem triple per message ---

void write(ByteWriter& w, const Hello& m) {
  w.u32(kMagic);
  w.u16(m.version);
  w.u64(m.model_hash);
  w.u8(static_cast<std::uint8_t>(m.role));
  writeText(w, m.name);
  w.u64(m.seed);
  w.f64(m.start_distance);
}

void read(ByteReader& r, Hello& m) {
  const std::uint32_t magic = r.u32();
  if (magic != kMagic) r.fail("not a Kumite peer (bad magic)");
  m.version = r.u16();
  if (m.version != kProtocolVersion)
    r.fail("the other side speaks protocol version " + num(m.version) + ", this program speaks version " + num(kProtocolVersion));
  m.model_hash = r.u64();
  const std::uint8_t role = r.u8();
  if (role > static_cast<std::uint8_t>(Role::Spectator)) r.fail("role " + num(role) + " is neither player (0) nor spectator (1)");
  m.role = static_cast<Role>(role);
  m.name = readText(r, "name", kMaxNameBytes);
  m.seed = r.u64();
  m.start_distance = readF64(r, "start_distance");
}

std::string problem(const Hello& m) {
  if (m.version != kProtocolVersion) return "version: only version " + num(kProtocolVersion) + " can be encoded";
  if (m.role != Role::Player && m.role != Role::Spectator) return "role: out of range";
  if (auto p = textRule("name", m.name, kMaxNameBytes); !p.empty()) return p;
  return distanceRule(m.start_distance);
}

void write(ByteWriter& w, const Welcome& m) {
  w.u8(m.fighter);
  w.u64(m.seed);
  w.f64(m.start_distance);
  w.u8(m.input_delay);
  w.u16(m.hash_interval);
  writeF32(w, m.game_speed);
  w.u8(m.paused ? 1 : 0);
}

void read(ByteReader& r, Welcome& m) {
  m.fighter = r.u8();
  m.seed = r.u64();
  m.start_distance = readF64(r, "start_distance");
  m.input_delay = r.u8();
  m.hash_interval = r.u16();
  m.game_speed = readF32(r, "game_speed");
  m.paused = readBool(r, "paused");
}

std::string problem(const Welcome& m) {
  if (m.fighter > 1 && m.fighter != kSpectatorSeat)
    return "fighter: " + num(m.fighter) + " is not 0, 1 or the spectator seat (255)";
  if (auto p = distanceRule(m.start_distance); !p.empty()) return p;
  if (m.input_delay > kMaxInputDelay) return "input_delay: " + num(m.input_delay) + " frames, more than " + num(kMaxInputDelay);
  if (m.hash_interval == 0) return "hash_interval: must be at least 1 frame";
  return speedRule(m.game_speed);
}

void write(ByteWriter& w, const Refuse& m) { writeText(w, m.reason); }
void read(ByteReader& r, Refuse& m) { m.reason = readText(r, "reason", kMaxReasonBytes); }
std::string problem(const Refuse& m) { return textRule("reason", m.reason, kMaxReasonBytes); }

void write(ByteWriter& w, const Actions& m) {
  w.u8(static_cast<std::uint8_t>(m.frames.size()));
  for (const FrameAction& f : m.frames) {
    w.u32(f.frame);
    writeAction(w, f.action);
    w.u8(static_cast<std::uint8_t>(f.predicted.size()));
    for (const Action& a : f.predicted) writeAction(w, a);
    w.raw(f.hud);
  }
}

void read(ByteReader& r, Actions& m) {
  const std::size_t count = r.u8();
  if (count == 0 || count > kMaxBatch) r.fail(num(count) + " frames in a batch (must be 1 to " + num(kMaxBatch) + ")");
  m.frames.resize(count);
  for (FrameAction& f : m.frames) {
    f.frame = r.u32();
    f.action = readAction(r);
    const std::size_t predicted = r.u8();
    if (predicted > kMaxPredicted)
      r.fail("frame " + num(f.frame) + ": " + num(predicted) + " predicted actions, more than " + num(kMaxPredicted));
    f.predicted.resize(predicted);
    for (Action& a : f.predicted) a = readAction(r);
    const auto hud = r.raw(kHudBytes);
    std::copy(hud.begin(), hud.end(), f.hud.begin());
  }
}

std::string problem(const Actions& m) {
  if (m.frames.empty() || m.frames.size() > kMaxBatch)
    return num(m.frames.size()) + " frames in a batch (must be 1 to " + num(kMaxBatch) + ")";
  for (std::size_t i = 0; i < m.frames.size(); ++i) {
    const FrameAction& f = m.frames[i];
    const std::string where = "frames[" + num(i) + "] (frame " + num(f.frame) + ")";
    if (i > 0 && f.frame != m.frames[i - 1].frame + 1u)
      return where + ": frames must be consecutive, follows frame " + num(m.frames[i - 1].frame);
    if (i > 0 && f.frame == 0) return where + ": frame number wrapped around";
    if (auto p = actionRule(f.action, where + ".action"); !p.empty()) return p;
    if (f.predicted.size() > kMaxPredicted)
      return where + ": " + num(f.predicted.size()) + " predicted actions, more than " + num(kMaxPredicted);
    for (std::size_t k = 0; k < f.predicted.size(); ++k)
      if (auto p = actionRule(f.predicted[k], where + ".predicted[" + num(k) + "]"); !p.empty()) return p;
  }
  return {};
}

void write(ByteWriter& w, const Ack& m) { w.u32(m.frame); }
void read(ByteReader& r, Ack& m) { m.frame = r.u32(); }
std::string problem(const Ack&) { return {}; }

void write(ByteWriter& w, const StateHash& m) {
  w.u32(m.frame);
  w.u64(m.hash);
}
void read(ByteReader& r, StateHash& m) {
  m.frame = r.u32();
  m.hash = r.u64();
}
std::string problem(const StateHash&) { return {}; }

void write(ByteWriter& w, const Snapshot& m) {
  w.u32(m.frame);
  w.u32(static_cast<std::uint32_t>(m.state.size()));
  w.raw(m.state);
}

void read(ByteReader& r, Snapshot& m) {
  m.frame = r.u32();
  const std::size_t n = r.u32();
  if (n == 0 || n > kMaxSnapshotBytes) r.fail("state of " + num(n) + " bytes (must be 1 to " + num(kMaxSnapshotBytes) + ")");
  const auto b = r.raw(n);
  m.state.assign(b.begin(), b.end());
}

std::string problem(const Snapshot& m) {
  if (m.state.empty() || m.state.size() > kMaxSnapshotBytes)
    return "state of " + num(m.state.size()) + " bytes (must be 1 to " + num(kMaxSnapshotBytes) + ")";
  return {};
}

template <typename Probe>
void writeProbe(ByteWriter& w, const Probe& m) {
  w.u32(m.sequence);
  w.u64(m.sent_us);
}
template <typename Probe>
void readProbe(ByteReader& r, Probe& m) {
  m.sequence = r.u32();
  m.sent_us = r.u64();
}
void write(ByteWriter& w, const Ping& m) { writeProbe(w, m); }
void read(ByteReader& r, Ping& m) { readProbe(r, m); }
std::string problem(const Ping&) { return {}; }
void write(ByteWriter& w, const Pong& m) { writeProbe(w, m); }
void read(ByteReader& r, Pong& m) { readProbe(r, m); }
std::string problem(const Pong&) { return {}; }

void write(ByteWriter& w, const Control& m) {
  w.u32(m.frame);
  writeF32(w, m.game_speed);
  w.u8(m.paused ? 1 : 0);
}
void read(ByteReader& r, Control& m) {
  m.frame = r.u32();
  m.game_speed = readF32(r, "game_speed");
  m.paused = readBool(r, "paused");
}
std::string problem(const Control& m) { return speedRule(m.game_speed); }

void write(ByteWriter& w, const Bye& m) {
  w.u8(static_cast<std::uint8_t>(m.code));
  writeText(w, m.reason);
}
void read(ByteReader& r, Bye& m) {
  const std::uint8_t code = r.u8();
  if (code > static_cast<std::uint8_t>(ByeCode::Desync)) r.fail("reason code " + num(code) + " is unknown");
  m.code = static_cast<ByeCode>(code);
  m.reason = readText(r, "reason", kMaxReasonBytes);
}
std::string problem(const Bye& m) {
  if (static_cast<std::uint8_t>(m.code) > static_cast<std::uint8_t>(ByeCode::Desync)) return "code: out of range";
  return textRule("reason", m.reason, kMaxReasonBytes);
}

void write(ByteWriter& w, const Stream& m) {
  w.u8(static_cast<std::uint8_t>(m.encoding));
  w.u32(static_cast<std::uint32_t>(m.payload.size()));
  w.raw(m.payload);
}
void read(ByteReader& r, Stream& m) {
  const std::uint8_t encoding = r.u8();
  if (encoding > static_cast<std::uint8_t>(StreamEncoding::Deflate))
    r.fail("encoding " + num(encoding) + " is neither plain (0) nor deflate (1)");
  m.encoding = static_cast<StreamEncoding>(encoding);
  const std::size_t n = r.u32();
  if (n == 0 || n > kMaxStreamPayloadBytes)
    r.fail("payload of " + num(n) + " bytes (must be 1 to " + num(kMaxStreamPayloadBytes) + ")");
  const auto b = r.raw(n);
  m.payload.assign(b.begin(), b.end());
}
std::string problem(const Stream& m) {
  if (static_cast<std::uint8_t>(m.encoding) > static_cast<std::uint8_t>(StreamEncoding::Deflate)) return "encoding: out of range";
  if (m.payload.empty() || m.payload.size() > kMaxStreamPayloadBytes)
    return "payload of " + num(m.payload.size()) + " bytes (must be 1 to " + num(kMaxStreamPayloadBytes) + ")";
  return {};
}

void write(ByteWriter& w, const StreamAck& m) {
  w.u32(m.frame);
  w.u8(m.resync ? 1 : 0);
}
void read(ByteReader& r, StreamAck& m) {
  m.frame = r.u32();
  m.resync = readBool(r, "resync");
}
std::string problem(const StreamAck&) { return {}; }

void write(ByteWriter& w, const Audience& m) {
  w.u16(m.spectators);
  w.u32(m.delay_ms);
}
void read(ByteReader& r, Audience& m) {
  m.spectators = r.u16();
  m.delay_ms = r.u32();
}
std::string problem(const Audience&) { return {}; }

// Reads the body of the message type at index I of Message, or the next index.
template <std::size_t I = 0>
Message readBody(MessageType type, ByteReader& r) {
  if constexpr (I == std::variant_size_v<Message>) {
    r.fail("unknown message type");  // unreachable: decode() checked the type
  } else {
    using T = std::variant_alternative_t<I, Message>;
    if (T::kType != type) return readBody<I + 1>(type, r);
    T m;
    read(r, m);
    if (const std::string p = problem(m); !p.empty()) r.fail(p);
    return m;
  }
}

// Code point of the UTF-8 sequence at s[i] (advancing i), or -1 when malformed; overlong
// forms, surrogates and values above U+10FFFF are malformed.
long nextCodePoint(std::string_view s, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(i);
  if (b0 < 0x80) return s[i++];
  std::size_t len = 0;
  unsigned char lo = 0x80, hi = 0xbf;
  long cp = 0;
  if (b0 >= 0xc2 && b0 <= 0xdf) {
    len = 2, cp = b0 & 0x1f;
  } else if (b0 >= 0xe0 && b0 <= 0xef) {
    len = 3, cp = b0 & 0x0f;
    if (b0 == 0xe0) lo = 0xa0;
    if (b0 == 0xed) hi = 0x9f;
  } else if (b0 >= 0xf0 && b0 <= 0xf4) {
    len = 4, cp = b0 & 0x07;
    if (b0 == 0xf0) lo = 0x90;
    if (b0 == 0xf4) hi = 0x8f;
  } else {
    return -1;
  }
  if (s.size() - i < len) return -1;
  for (std::size_t k = 1; k < len; ++k) {
    const unsigned char b = byte(i + k);
    if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xbf)) return -1;
    cp = (cp << 6) | (b & 0x3f);
  }
  i += len;
  return cp;
}

// Characters that would let a name or reason disturb the terminal or the HUD when shown:
// C0/C1 controls, DEL, line separators and bidirectional overrides.
bool unprintable(long cp) {
  return cp < 0x20 || (cp >= 0x7f && cp <= 0x9f) || cp == 0x2028 || cp == 0x2029 || (cp >= 0x202a && cp <= 0x202e) ||
         (cp >= 0x2066 && cp <= 0x2069) || cp == 0x200e || cp == 0x200f;
}

}  // namespace

std::string textProblem(std::string_view text, std::size_t max_bytes) {
  if (text.size() > max_bytes) return num(text.size()) + " bytes, more than the limit of " + num(max_bytes);
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t at = i;
    const long cp = nextCodePoint(text, i);
    if (cp < 0) return "byte " + num(at) + " is not valid UTF-8";
    if (unprintable(cp)) return "byte " + num(at) + " is a control or formatting character";
  }
  return {};
}

std::string_view messageName(MessageType type) {
  switch (type) {
    case MessageType::Hello: return "Hello";
    case MessageType::Welcome: return "Welcome";
    case MessageType::Refuse: return "Refuse";
    case MessageType::Actions: return "Actions";
    case MessageType::Ack: return "Ack";
    case MessageType::StateHash: return "StateHash";
    case MessageType::Snapshot: return "Snapshot";
    case MessageType::Ping: return "Ping";
    case MessageType::Pong: return "Pong";
    case MessageType::Control: return "Control";
    case MessageType::Bye: return "Bye";
    case MessageType::Stream: return "Stream";
    case MessageType::StreamAck: return "StreamAck";
    case MessageType::Audience: return "Audience";
  }
  return "unknown";
}

MessageType typeOf(const Message& message) {
  return std::visit([](const auto& m) { return std::decay_t<decltype(m)>::kType; }, message);
}

std::vector<std::uint8_t> encode(const Message& message) {
  return std::visit(
      [](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if (const std::string p = problem(m); !p.empty())
          throw std::invalid_argument("cannot encode " + std::string(messageName(T::kType)) + ": " + p);
        ByteWriter w;
        w.u8(static_cast<std::uint8_t>(T::kType));
        write(w, m);
        // Every message's limits keep it far below kMaxPacketBytes; this guards the rule.
        if (w.bytes().size() > kMaxPacketBytes) throw std::invalid_argument("cannot encode: packet exceeds kMaxPacketBytes");
        return w.take();
      },
      message);
}

Message decode(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) throw DecodeError("packet: empty");
  if (bytes.size() > kMaxPacketBytes)
    throw DecodeError("packet: " + num(bytes.size()) + " bytes, more than the limit of " + num(kMaxPacketBytes));
  const auto type = static_cast<MessageType>(bytes[0]);
  const std::string_view name = messageName(type);
  if (name == "unknown") throw DecodeError("packet: unknown message type " + num(bytes[0]));
  ByteReader r(bytes, std::string(name) + " message");
  r.u8();
  Message m = readBody(type, r);
  r.expectEnd();
  return m;
}

}  // namespace kumite::net
