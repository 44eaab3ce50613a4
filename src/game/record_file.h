#pragma once
// The match record file: the match stream (match_stream.h) in a file (DESIGN.md, "A match
// record is the same stream in a file"). Version 2, little-endian (ByteWriter):
//
//   magic u32 "KMRC" (0x43524d4b), version u16 = 2,
//   program_version text (the program that wrote it, at most kMaxStreamProgramBytes),
//   model_hash u64 (Model::hash of the recording program's model),
//   recorder u8 (the fighter the recording program played, 0 or 1; 2: neither, e.g. AI
//     against AI or a spectator),
//   entries u32 (1..kMaxRecordEntries), then per entry: length u32 (1..kMaxStreamEntryBytes)
//     and one encodeStreamEntry() of that length; the first entry is the Header,
//   checksum u64: FNV-1a 64 of every byte before it (a damaged copy is refused, not replayed).
//
// The first 6 bytes never change, so every version can tell a record of another version
// apart. Version 1 (match_record.h, network play only) is still read: it is turned into the
// same entries (frames without tasks, no snapshots). A later version is refused with a
// message saying so. Files are written to a temporary name and renamed into place, so a
// crash never leaves half a record under the real name.

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "game/match_record.h"
#include "game/match_stream.h"
#include "game/stream_builder.h"

namespace kumite {

/// Version written by this build; versions 1 to this one are read.
inline constexpr std::uint16_t kRecordVersion = 2;
/// Most entries a record may hold (a 12-hour match at one batch per second, with margin).
inline constexpr std::size_t kMaxRecordEntries = 1u << 20;
/// Frames between a record's keyframe snapshots (3 s of game time): a seek steps at most this many.
inline constexpr std::uint32_t kRecordKeyframeInterval = 90;
/// `recorder` of a record no player wrote (AI against AI, a spectator).
inline constexpr std::uint8_t kRecordNoFighter = 2;

/// A record that cannot be read: what() says which file and why, for a person.
class RecordError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A whole match record: who wrote it and the stream.
struct Record {
  std::uint16_t version = kRecordVersion;  ///< of the file it was read from
  std::string program_version;             ///< "kumite 0.1.0"; version 1 files: "" (not recorded)
  std::uint64_t model_hash = 0;
  std::uint8_t recorder = kRecordNoFighter;  ///< 0, 1 or kRecordNoFighter
  std::vector<StreamEntry> entries;          ///< the Header first

  /// The Header entry (throws RecordError if the first entry is not one).
  const StreamHeader& header() const;

  friend bool operator==(const Record&, const Record&) = default;
};

/// The bytes of a version-2 file. Throws std::invalid_argument if an entry breaks a rule of
/// the codec, or if the record has no header first.
std::vector<std::uint8_t> encodeRecord(const Record& record);
/// Reads a file's bytes, any version this build knows. Throws RecordError naming `name` and
/// the problem: not a record, a later version, truncated, damaged, or an invalid entry.
Record decodeRecord(std::span<const std::uint8_t> bytes, const std::string& name = "match record");

/// Writes `record` to `path` through a temporary file in the same folder and a rename.
/// Throws std::runtime_error naming the path on failure (the temporary file is removed).
void saveRecord(const std::filesystem::path& path, const Record& record);
/// Reads a record file. Throws RecordError (unreadable or not a valid record).
Record loadRecord(const std::filesystem::path& path);

/// A version-1 record as the stream it stands for: the header from its fields (frame 0 from
/// seed and start distance), batches of frames with Null tasks, the host's hashes of the
/// checked frames, the desyncs and the end. `program_version` is left empty.
Record recordFromV1(const MatchRecord& v1);

/// The version-2 record of a network match from what a peer keeps (both action streams, the
/// hash comparisons, desyncs, the end) and the states it stepped through at keyframe frames:
/// the stream of recordFromV1 with a snapshot of the start and of each keyframe, so a replay
/// seeks fast. The Hash entries are the host's hashes as the players exchanged them and the
/// End the peer's own, so a re-simulation checks against the match itself. Costs no
/// simulation (a peer saves it at the end of a match of any length).
/// `tasks` (optional, one per action) are both players' HUD tasks of each frame.
Record recordOfNetworkMatch(const Model& model, const MatchRecord& match, const std::map<std::uint32_t, MatchState>& keyframes,
                            std::span<const std::array<FighterTasks, 2>> tasks = {});

/// Writes `bytes` to `path` through a temporary file and a rename (the one rule for every
/// file a match leaves). Throws std::runtime_error naming the path.
void writeFileAtomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

/// Why `record`, played with Model hash `hash` (its file's or its stream header's), cannot be
/// played with `model`'s data: "" if the hashes agree; otherwise both hashes, and first, when
/// its snapshots hold states of another layout, "its states are state version N, this build
/// reads M" with the program that wrote it.
std::string modelMismatch(const Model& model, const Record& record, std::uint64_t hash);

/// This program's version text, as records carry it ("kumite 0.1.0").
std::string programVersion();

}  // namespace kumite
