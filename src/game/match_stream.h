#pragma once
// The match stream: the one sequence of entries that spectators over ENet, the Redis fan-out,
// match records and replays all carry (DESIGN.md: "a match record is the same stream in a
// file"). This header holds the entries and their exact byte layout; StreamFollower
// (stream_follower.h) turns entries back into states.
//
// Every entry is little-endian (ByteWriter/ByteReader); floats are IEEE-754 bit patterns and
// must be finite; a "text" is a u16 byte count and that many bytes of printable UTF-8 (no
// control or formatting characters, net::textProblem); a u8 that holds a bool is 0 or 1.
// decodeStreamEntry() trusts nothing: sizes, counts, enums, floats and ranges below are all
// checked, anything else is refused with a DecodeError saying what was wrong, and an entry
// has exactly one encoding (what decodes re-encodes to the same bytes).
//
// Every entry starts with its kind (u8, StreamKind). Offsets count from that byte.
//
//   Header    1  off 1 magic u32 = kStreamMagic ("KMSH"), off 5 version u16 = kStreamVersion
//                off 7 program_version: text, at most kMaxStreamProgramBytes
//                then model_hash u64 (Model::hash), seed u64, start_distance f64 (m, [0, 10];
//                0: the model's default), names: 2 texts of at most kMaxStreamNameBytes
//                (fighter 0 = host), hash_interval u16 (>= 1), input_delay u8 (<= 30),
//                game_speed f32 ([0.12, 1.0]) and paused u8 in force at frame 0.
//              The first 7 bytes never change across versions, so any version can tell
//              another version apart and say so.
//   Snapshot  2  off 1 frame u32 (the next frame to step), off 5 length u32
//                (1..kMaxStreamSnapshotBytes), off 9 MatchState bytes (MatchState::toBytes;
//                they start with "KMST"; the follower decodes them against its Model and
//                checks that their frame is `frame`).
//   Frames    3  off 1 first_frame u32, off 5 count u16 (1..kMaxStreamBatch), then `count`
//                frames, numbered first_frame, first_frame + 1, ... (first_frame + count - 1
//                must not pass the u32 range). Each frame:
//                  actions: 2 x (16 x target i16 in ±32767, rail i16 in ±Action::kRailScale,
//                             crouch i16 in ±Action::kCrouchScale)
//                  tasks u8: 1 = both fighters' tasks follow, 0 = the same as the previous
//                    frame of this entry (the first frame always has 1; 1 is written only
//                    when they changed), then if 1: 2 fighters x 2 hands x StreamTask
//                  StreamTask: kind u8 (TaskKind), target u8 (HitTarget; a Punch has Head
//                    or Chest, every other kind None), position 3 x f64 (m, each |x| <= 100),
//                    start_frame u32, path: PathBytes (src/game/hud_tasks.h; only a Punch
//                    has a path)                                              (67 bytes)
//                (73 bytes per frame, 341 when the tasks change)
//   Control   4  off 1 frame u32 from which they apply, off 5 game_speed f32 ([0.12, 1.0]),
//                off 9 paused u8                                              (10 bytes)
//   Hash      5  off 1 frame u32, off 5 hash u64 of the host's confirmed state whose frame
//                is `frame`                                                   (13 bytes)
//   Desync    6  off 1 frame u32, off 5 text (which fields differed), at most
//                kMaxStreamTextBytes
//   End       7  off 1 final_frame u32 (the frame of the final state, as the final line
//                prints it), off 5 final_hash u64, off 13 scores 2 x i32 (>= 0),
//                off 21 result u8 (MatchResult), off 22 end u8 (RecordEnd),
//                off 23 agreed u8 (both players confirmed the final hash),
//                off 24 reason: text, at most kMaxStreamTextBytes
//
// A whole entry is at most kMaxStreamEntryBytes and has no trailing bytes.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "game/match_record.h"
#include "kumite/control/task.h"
#include "kumite/sim/action.h"
#include "kumite/sim/errors.h"
#include "kumite/sim/match_state.h"

namespace kumite {

/// "KMSH" as a little-endian u32: the first field of a Header entry.
inline constexpr std::uint32_t kStreamMagic = 0x48534d4bu;
/// Version of this layout; bump it whenever any entry changes.
inline constexpr std::uint16_t kStreamVersion = 3;  // 3: actions carry the crouch command (2: curved punch paths)
/// Largest entry decodeStreamEntry() accepts, bytes.
inline constexpr std::size_t kMaxStreamEntryBytes = 64 * 1024;
/// Largest snapshot payload (MatchState bytes).
inline constexpr std::size_t kMaxStreamSnapshotBytes = 16 * 1024;
/// Most frames in one Frames entry (8 s of game time).
inline constexpr std::size_t kMaxStreamBatch = 240;
/// Longest player name, bytes of UTF-8 (as on the wire).
inline constexpr std::size_t kMaxStreamNameBytes = 32;
/// Longest program version text.
inline constexpr std::size_t kMaxStreamProgramBytes = 64;
/// Longest desync or end reason text.
inline constexpr std::size_t kMaxStreamTextBytes = 1000;
/// Largest |coordinate| of a Move task's position, m.
inline constexpr double kMaxStreamTaskPosition = 100.0;

/// The first byte of every entry.
enum class StreamKind : std::uint8_t { Header = 1, Snapshot = 2, Frames = 3, Control = 4, Hash = 5, Desync = 6, End = 7 };

/// How the match is played: the first entry of every stream.
struct StreamHeader {
  static constexpr StreamKind kKind = StreamKind::Header;
  std::uint16_t version = kStreamVersion;  ///< written by the codec; decode refuses any other
  std::string program_version;             ///< e.g. "kumite 0.1.0", filled by the caller
  std::uint64_t model_hash = 0;            ///< Model::hash of the players' model
  std::uint64_t seed = 0;
  double start_distance = 0;         ///< m, 0 for the model's default
  std::array<std::string, 2> names;  ///< [0] the host's fighter
  std::uint16_t hash_interval = 30;  ///< frames between Hash entries
  std::uint8_t input_delay = 0;      ///< the players' input delay, frames
  float game_speed = 1.0f;           ///< in force at frame 0
  bool paused = false;               ///< in force at frame 0

  friend bool operator==(const StreamHeader&, const StreamHeader&) = default;
};

/// A whole state to start or repair from: the next frame to step is `frame`.
struct StreamSnapshot {
  static constexpr StreamKind kKind = StreamKind::Snapshot;
  std::uint32_t frame = 0;
  std::vector<std::uint8_t> state;  ///< MatchState::toBytes

  friend bool operator==(const StreamSnapshot&, const StreamSnapshot&) = default;
};

/// One confirmed frame: what both fighters did and what both players had asked for.
struct StreamFrame {
  std::array<Action, 2> actions;      ///< [0] fighter 0's
  std::array<FighterTasks, 2> tasks;  ///< both players' tasks as their HUD draws them

  friend bool operator==(const StreamFrame&, const StreamFrame&) = default;
};

/// A batch of consecutive confirmed frames.
struct StreamFrames {
  static constexpr StreamKind kKind = StreamKind::Frames;
  std::uint32_t first_frame = 0;
  std::vector<StreamFrame> frames;  ///< 1..kMaxStreamBatch

  /// The frame after the last one (the state frame once they are stepped).
  std::uint32_t endFrame() const { return first_frame + static_cast<std::uint32_t>(frames.size()); }

  friend bool operator==(const StreamFrames&, const StreamFrames&) = default;
};

/// The host's announced game speed and pause, in force from `frame` on.
struct StreamControl {
  static constexpr StreamKind kKind = StreamKind::Control;
  std::uint32_t frame = 0;
  float game_speed = 1.0f;
  bool paused = false;

  friend bool operator==(const StreamControl&, const StreamControl&) = default;
};

/// The hash of the host's confirmed state at `frame`.
struct StreamHash {
  static constexpr StreamKind kKind = StreamKind::Hash;
  std::uint32_t frame = 0;
  std::uint64_t hash = 0;

  friend bool operator==(const StreamHash&, const StreamHash&) = default;
};

/// A desync the players detected (and the host's snapshot repaired).
struct StreamDesync {
  static constexpr StreamKind kKind = StreamKind::Desync;
  std::uint32_t frame = 0;
  std::string text;  ///< which fields differed

  friend bool operator==(const StreamDesync&, const StreamDesync&) = default;
};

/// How the match ended: the last entry of a finished stream.
struct StreamEnd {
  static constexpr StreamKind kKind = StreamKind::End;
  std::uint32_t final_frame = 0;
  std::uint64_t final_hash = 0;
  std::array<std::int32_t, 2> score{};
  MatchResult result = MatchResult::Running;
  RecordEnd end = RecordEnd::MatchOver;
  bool agreed = false;
  std::string reason;

  friend bool operator==(const StreamEnd&, const StreamEnd&) = default;
};

/// Any entry.
using StreamEntry = std::variant<StreamHeader, StreamSnapshot, StreamFrames, StreamControl, StreamHash, StreamDesync, StreamEnd>;

/// The bytes of `entry`. Throws std::invalid_argument naming the field if the entry breaks a
/// rule above (decode would refuse it); the header's version is always kStreamVersion.
std::vector<std::uint8_t> encodeStreamEntry(const StreamEntry& entry);

/// Decodes one entry. Throws DecodeError, naming the entry and the problem, on anything that
/// is not exactly one valid entry; never reads out of bounds.
StreamEntry decodeStreamEntry(std::span<const std::uint8_t> bytes);

/// The kind of `entry`.
StreamKind kindOf(const StreamEntry& entry);

/// "header", "snapshot", "frames", "control", "hash", "desync", "end" ("unknown" otherwise):
/// the name Redis entries carry in their `kind` field.
std::string_view streamKindName(StreamKind kind);

/// The frame an entry is about: the snapshot's, the first of a batch, the final frame...
/// (0 for the header).
std::uint32_t frameOf(const StreamEntry& entry);

}  // namespace kumite
