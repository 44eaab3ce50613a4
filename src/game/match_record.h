#pragma once
// The match record of a network match: enough to replay it and to see where it went wrong
// (a replay viewer comes later). Saved at every ending, faults included.
//
// File layout (little-endian, ByteWriter): magic "KMRC" (u32 0x43524d4b), version u16, then
//   model_hash u64, simulation_hash u64, seed u64, start_distance f64, local_fighter u8,
//   names: 2 texts (fighter 0 = host, fighter 1 = joiner), input_delay u8 (the handshake's),
//   hash_interval u16,
//   frames u32, then per frame: fighter 0's action, fighter 1's action (16 x i16 + i16 each:
//   targets and rail; version 1 predates the crouch, whose command it cannot hold),
//   checks u32, then per hash comparison: frame u32, own u64, peer u64, kind u8 (HashEvent::Kind),
//   desyncs u32, then per desync: frame u32, text (what differed),
//   result: final frame u32, final hash u64, scores 2 x i32, result u8 (MatchResult),
//           end u8 (RecordEnd), agreed u8 (0/1: both peers confirmed the final hash), reason text.
// Texts are a u16 byte count and UTF-8 bytes. Version 1 is this layout.

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "kumite/sim/action.h"
#include "kumite/sim/match_state.h"

namespace kumite {

/// How a recorded match ended.
enum class RecordEnd : std::uint8_t {
  MatchOver = 0,      ///< the state says the match is over
  FrameLimit = 1,     ///< a peer's --frames was reached
  Quit = 2,           ///< a player left
  PeerLost = 3,       ///< the connection timed out or closed without a goodbye
  ProtocolError = 4,  ///< the opponent sent something invalid
};

/// Everything a network match leaves behind.
struct MatchRecord {
  /// Magic at the start of the file: "KMRC".
  static constexpr std::uint32_t kMagic = 0x43524d4bu;
  /// Version of the layout; bump it whenever the layout changes.
  static constexpr std::uint16_t kVersion = 1;

  /// One hash comparison.
  struct Check {
    std::uint32_t frame = 0;
    std::uint64_t own = 0, peer = 0;
    std::uint8_t kind = 0;  ///< HashEvent::Kind
    friend bool operator==(const Check&, const Check&) = default;
  };
  /// One desync as it was logged.
  struct Desync {
    std::uint32_t frame = 0;
    std::string text;  ///< which fields differed and by how much
    friend bool operator==(const Desync&, const Desync&) = default;
  };

  std::uint64_t model_hash = 0;
  std::uint64_t simulation_hash = 0;
  std::uint64_t seed = 0;
  double start_distance = 0;
  std::uint8_t local_fighter = 0;  ///< which fighter the recording peer played
  std::array<std::string, 2> names;
  std::uint8_t input_delay = 0;
  std::uint16_t hash_interval = 0;
  std::vector<std::array<Action, 2>> actions;  ///< both actions of every stepped frame, frame 0 first
  std::vector<Check> checks;
  std::vector<Desync> desyncs;
  std::uint32_t final_frame = 0;
  std::uint64_t final_hash = 0;
  std::array<std::int32_t, 2> score{};
  MatchResult result = MatchResult::Running;
  RecordEnd end = RecordEnd::MatchOver;
  bool agreed = false;
  std::string reason;

  /// The bytes of the file; throws std::invalid_argument for an action with a crouch
  /// command, which version 1 cannot hold (in-memory records of a match can).
  std::vector<std::uint8_t> toBytes() const;
  /// Decodes a file; throws DecodeError on anything malformed or of another version.
  static MatchRecord fromBytes(std::span<const std::uint8_t> bytes);
  /// Writes the file; throws std::runtime_error naming the path on failure.
  void save(const std::filesystem::path& path) const;
  /// Reads a file; throws std::runtime_error (unreadable) or DecodeError (malformed).
  static MatchRecord load(const std::filesystem::path& path);

  friend bool operator==(const MatchRecord&, const MatchRecord&) = default;
};

/// "match_over", "frame_limit", "quit", "peer_lost", "protocol_error".
const char* recordEndName(RecordEnd end);

}  // namespace kumite
