#pragma once
// A real local match (AI against AI through the planner, budgets in generations, so the
// same on every run) recorded as a match stream: what the stream, Redis and replay tests
// follow and compare against.

#include <cstdint>
#include <vector>

#include "game/match_stream.h"
#include "game/stream_builder.h"

namespace kumite::test {

/// A recorded match: its stream entries and the state it ended in.
struct RecordedMatch {
  std::vector<StreamEntry> entries;  ///< header ... end, as StreamBuilder cut them
  MatchState final_state;
  std::uint64_t final_hash = 0;
};

/// Where a recorded match's actions come from.
enum class MatchSource {
  Ai,      ///< LocalSession, AI against AI through the planner (about 0.1 s of CPU per frame)
  Random,  ///< the seeded random scenario stepped by a World (fast), with scripted HUD tasks
};

/// Plays `frames` frames (fewer if the match ends) of a match with `seed` and records it.
/// Computed once per arguments per test process.
const RecordedMatch& recordedMatch(MatchSource source, int frames, std::uint64_t seed, StreamBuilderConfig config = {});

/// The header StreamBuilder starts a recorded match with.
StreamHeader recordedHeader(const Model& model, std::uint64_t seed);

}  // namespace kumite::test
