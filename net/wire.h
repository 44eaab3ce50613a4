#pragma once
// The wire format: every message two Kumite peers (and spectators) exchange, with its exact
// byte layout. Everything is little-endian (ByteWriter/ByteReader); floats are IEEE-754 bit
// patterns; a "text" is a uint16 byte count followed by that many bytes of printable UTF-8
// (no control characters, no bidirectional overrides, so a name or a reason can be shown as
// is). decode() trusts nothing: every length, count, enum, float and range below is checked,
// and anything else is refused with a DecodeError saying what was wrong.
//
// Every message starts with its type (u8, MessageType). Offsets below count from that byte.
//
//   Hello      1  off 1 magic u32 = kMagic (the bytes 'K' 'M' 'T' 'E')      handshake, both ways
//                 off 5 version u16 = kProtocolVersion
//                 off 7 model_hash u64 (Model::hash of the parsed data)
//                 off 15 role u8 (Role)
//                 off 16 name: text, at most kMaxNameBytes
//                 then seed u64, start_distance f64 (the host's settings; a joiner sends 0, 0)
//              The first 7 bytes (type, magic, version) never change across protocol versions,
//              so a peer of any version can tell another version apart and say so.
//   Welcome    2  off 1 fighter u8 (0 or 1; kSpectatorSeat for a spectator)   host -> joiner
//                 off 2 seed u64, off 10 start_distance f64, off 18 input_delay u8,
//                 off 19 hash_interval u16, off 21 game_speed f32, off 25 paused u8   (26 bytes)
//   Refuse     3  off 1 reason: text, at most kMaxReasonBytes                  host -> joiner
//   Actions    4  off 1 count u8 (1..kMaxBatch), then `count` FrameActions, frames consecutive
//                 FrameAction: frame u32
//                              action: 16 x target i16, rail i16, crouch i16 (36 bytes)
//                              predicted count u8 (0..kMaxPredicted), then that many actions
//                              hud: kHudBytes (110) bytes, opaque here: the sender's two hand
//                              tasks as the game layer summarizes them for the HUD
//                              (src/game/hud_tasks.h, which validates them)
//                              (151 + 36 x predicted bytes; a full batch is 14050 bytes)
//   Ack        5  off 1 frame u32: every frame up to this one has arrived      (5 bytes)
//   StateHash  6  off 1 frame u32, off 5 hash u64                              (13 bytes)
//   Snapshot   7  off 1 frame u32, off 5 length u32 (1..kMaxSnapshotBytes), off 9 MatchState bytes
//   Ping       8  off 1 sequence u32, off 5 sent_us u64                        (13 bytes)
//   Pong       9  off 1 sequence u32, off 5 sent_us u64 (copied from the Ping) (13 bytes)
//   Control   10  off 1 frame u32, off 5 game_speed f32, off 9 paused u8       (10 bytes)
//   Bye       11  off 1 code u8 (ByeCode), off 2 reason: text, at most kMaxReasonBytes
//   Stream    12  off 1 encoding u8 (StreamEncoding), off 2 length u32 (1..kMaxStreamPayloadBytes),
//                 off 6 payload: one match stream entry (src/game/match_stream.h), deflated
//                 when encoding is Deflate; opaque here                       host -> spectator
//   StreamAck 13  off 1 frame u32: the spectator holds the stream up to this frame,
//                 off 5 resync u8: its state disagreed with a host hash; it wants a snapshot
//                                                                  (6 bytes)  spectator -> host
//   Audience  14  off 1 spectators u16 (how many watch), off 3 delay_ms u32 (how far behind
//                 live the spectators' stream runs)                   (7 bytes)  host -> joiner, spectators
//
// A u8 that holds a bool is 0 or 1. A whole packet is at most kMaxPacketBytes and has no
// trailing bytes. ENet fragments anything over its MTU (~1400 bytes) and sends an unreliable
// packet that needs fragments as reliable fragments (ENet 1.3.17): senders keep Actions under
// the MTU by giving only the newest FrameAction its predicted actions.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "kumite/sim/action.h"
#include "kumite/sim/errors.h"
#include "kumite/sim/match_state.h"

namespace kumite::net {

/// "KMTE" as a little-endian u32: the first bytes of every Hello.
inline constexpr std::uint32_t kMagic = 0x45544d4bu;
/// Version of this layout; bump it whenever any message changes.
inline constexpr std::uint16_t kProtocolVersion = 4;  // 4: actions carry the crouch command (3: curved punch paths)
/// Largest packet decode() accepts, bytes.
inline constexpr std::size_t kMaxPacketBytes = 64 * 1024;
/// Longest player name, bytes of UTF-8.
inline constexpr std::size_t kMaxNameBytes = 32;
/// Longest Refuse or Bye reason, bytes of UTF-8.
inline constexpr std::size_t kMaxReasonBytes = 200;
/// Most FrameActions in one Actions message.
inline constexpr std::size_t kMaxBatch = 32;
/// Most predicted actions in one FrameAction.
inline constexpr std::size_t kMaxPredicted = 8;
/// Largest Snapshot payload (MatchState bytes).
inline constexpr std::size_t kMaxSnapshotBytes = 16 * 1024;
/// Slowest game speed (the fraction of real time at which the 30 Hz frames run).
inline constexpr float kMinGameSpeed = 0.12f;
/// Fastest game speed: real time.
inline constexpr float kMaxGameSpeed = 1.0f;
/// Largest input delay a host may announce, frames.
inline constexpr std::uint8_t kMaxInputDelay = 30;
/// Largest start distance, m (0 means "the model's default").
inline constexpr double kMaxStartDistance = 10.0;
/// Largest Stream payload.
inline constexpr std::size_t kMaxStreamPayloadBytes = 60 * 1024;
/// Bytes of FrameAction::hud.
inline constexpr std::size_t kHudBytes = 110;
/// Welcome::fighter of a spectator.
inline constexpr std::uint8_t kSpectatorSeat = 0xff;

/// The first byte of every message.
enum class MessageType : std::uint8_t {
  Hello = 1,
  Welcome = 2,
  Refuse = 3,
  Actions = 4,
  Ack = 5,
  StateHash = 6,
  Snapshot = 7,
  Ping = 8,
  Pong = 9,
  Control = 10,
  Bye = 11,
  Stream = 12,
  StreamAck = 13,
  Audience = 14,
};

/// What a connecting program wants to be.
enum class Role : std::uint8_t { Player = 0, Spectator = 1 };

/// Why a peer leaves.
enum class ByeCode : std::uint8_t {
  Quit = 0,           ///< the player left
  MatchOver = 1,      ///< the match ended normally
  ProtocolError = 2,  ///< the other side sent something invalid
  Desync = 3,         ///< states diverged and could not be repaired
};

/// The handshake: who is talking, with which protocol and model. Sent by both sides.
struct Hello {
  static constexpr MessageType kType = MessageType::Hello;
  std::uint16_t version = kProtocolVersion;  ///< decode() refuses any other version
  std::uint64_t model_hash = 0;
  Role role = Role::Player;
  std::string name;           ///< at most kMaxNameBytes of printable UTF-8
  std::uint64_t seed = 0;     ///< host only: the match seed
  double start_distance = 0;  ///< host only: m between the pelvises, 0 for the model's default

  friend bool operator==(const Hello&, const Hello&) = default;
};

/// The host accepts a joiner and tells it how the match is played.
struct Welcome {
  static constexpr MessageType kType = MessageType::Welcome;
  std::uint8_t fighter = 1;  ///< 0 or 1, or kSpectatorSeat
  std::uint64_t seed = 0;
  double start_distance = 0;         ///< m, 0 for the model's default
  std::uint8_t input_delay = 3;      ///< frames, at most kMaxInputDelay
  std::uint16_t hash_interval = 30;  ///< frames between StateHash exchanges, at least 1
  float game_speed = 1.0f;           ///< in [kMinGameSpeed, kMaxGameSpeed]
  bool paused = false;

  friend bool operator==(const Welcome&, const Welcome&) = default;
};

/// The host turns a joiner away, with a reason a person can read.
struct Refuse {
  static constexpr MessageType kType = MessageType::Refuse;
  std::string reason;  ///< at most kMaxReasonBytes of printable UTF-8

  friend bool operator==(const Refuse&, const Refuse&) = default;
};

/// One frame's action of the sender, with what the opponent needs alongside it.
struct FrameAction {
  std::uint32_t frame = 0;
  Action action;  ///< rail within ±Action::kRailScale, crouch within ±Action::kCrouchScale, targets within ±32767
  std::vector<Action> predicted;              ///< actions planned for frame+1, frame+2, ...; at most kMaxPredicted
  std::array<std::uint8_t, kHudBytes> hud{};  ///< the sender's tasks for the HUD, opaque to the wire

  friend bool operator==(const FrameAction&, const FrameAction&) = default;
};

/// Every action the other side has not acknowledged yet, oldest first.
struct Actions {
  static constexpr MessageType kType = MessageType::Actions;
  std::vector<FrameAction> frames;  ///< 1..kMaxBatch, consecutive frame numbers

  friend bool operator==(const Actions&, const Actions&) = default;
};

/// Every frame up to `frame` has arrived; the sender may stop repeating them.
struct Ack {
  static constexpr MessageType kType = MessageType::Ack;
  std::uint32_t frame = 0;

  friend bool operator==(const Ack&, const Ack&) = default;
};

/// The hash of a confirmed frame's state, for desync detection.
struct StateHash {
  static constexpr MessageType kType = MessageType::StateHash;
  std::uint32_t frame = 0;
  std::uint64_t hash = 0;

  friend bool operator==(const StateHash&, const StateHash&) = default;
};

/// The host's canonical state of `frame`, after a hash mismatch or for a spectator. The
/// bytes stay opaque here; the receiver decodes them with MatchState::fromBytes.
struct Snapshot {
  static constexpr MessageType kType = MessageType::Snapshot;
  std::uint32_t frame = 0;
  std::vector<std::uint8_t> state;  ///< 1..kMaxSnapshotBytes

  friend bool operator==(const Snapshot&, const Snapshot&) = default;
};

/// A round-trip probe; the receiver answers with a Pong carrying the same fields.
struct Ping {
  static constexpr MessageType kType = MessageType::Ping;
  std::uint32_t sequence = 0;
  std::uint64_t sent_us = 0;  ///< sender's clock, µs

  friend bool operator==(const Ping&, const Ping&) = default;
};

/// The answer to a Ping.
struct Pong {
  static constexpr MessageType kType = MessageType::Pong;
  std::uint32_t sequence = 0;
  std::uint64_t sent_us = 0;  ///< copied from the Ping

  friend bool operator==(const Pong&, const Pong&) = default;
};

/// The host changes game speed or pause, from frame `frame` on (both peers switch on the
/// same frame).
struct Control {
  static constexpr MessageType kType = MessageType::Control;
  std::uint32_t frame = 0;
  float game_speed = 1.0f;  ///< in [kMinGameSpeed, kMaxGameSpeed]
  bool paused = false;

  friend bool operator==(const Control&, const Control&) = default;
};

/// The sender is leaving.
struct Bye {
  static constexpr MessageType kType = MessageType::Bye;
  ByeCode code = ByeCode::Quit;
  std::string reason;  ///< at most kMaxReasonBytes of printable UTF-8

  friend bool operator==(const Bye&, const Bye&) = default;
};

/// How a Stream payload is packed.
enum class StreamEncoding : std::uint8_t {
  Plain = 0,    ///< the entry's bytes as they are
  Deflate = 1,  ///< zlib-deflated entry bytes
};

/// Part of the delayed match stream, host to spectator.
struct Stream {
  static constexpr MessageType kType = MessageType::Stream;
  StreamEncoding encoding = StreamEncoding::Plain;
  std::vector<std::uint8_t> payload;  ///< 1..kMaxStreamPayloadBytes

  friend bool operator==(const Stream&, const Stream&) = default;
};

/// A spectator's acknowledgement of the stream (its only message besides the handshake,
/// probes and goodbye).
struct StreamAck {
  static constexpr MessageType kType = MessageType::StreamAck;
  std::uint32_t frame = 0;  ///< the spectator holds the stream up to this frame
  bool resync = false;      ///< its state drifted: it asks for a new snapshot

  friend bool operator==(const StreamAck&, const StreamAck&) = default;
};

/// How many are watching, host to joiner and spectators (sent when it changes).
struct Audience {
  static constexpr MessageType kType = MessageType::Audience;
  std::uint16_t spectators = 0;
  std::uint32_t delay_ms = 0;  ///< the spectators' delay behind live

  friend bool operator==(const Audience&, const Audience&) = default;
};

/// Any message.
using Message = std::variant<Hello, Welcome, Refuse, Actions, Ack, StateHash, Snapshot, Ping, Pong, Control, Bye, Stream,
                             StreamAck, Audience>;

/// The bytes of `message`. Throws std::invalid_argument when a field breaks a rule above
/// (decode would refuse it), so a peer never sends what the other side must reject.
std::vector<std::uint8_t> encode(const Message& message);

/// Decodes one packet. Throws DecodeError, naming the message and the problem, on anything
/// that is not exactly one valid message; never reads out of bounds.
Message decode(std::span<const std::uint8_t> bytes);

/// The type of `message`.
MessageType typeOf(const Message& message);

/// "Hello", "Actions", ... ("unknown" for a value outside MessageType).
std::string_view messageName(MessageType type);

/// Why `text` is not a valid wire text of at most `max_bytes`, or empty when it is.
std::string textProblem(std::string_view text, std::size_t max_bytes);

}  // namespace kumite::net
