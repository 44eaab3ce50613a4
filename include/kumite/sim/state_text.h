#pragma once
// A readable, diffable text form of a MatchState (0 A.D.'s out-of-sync dumps): one
// "key = value" line per field (state_fields.h), reals with 17 significant digits so the
// text gives back exactly the same state, a comment with each field's unit. Two dumps of
// states that differ in one field differ in one line.

#include <filesystem>
#include <string>

#include "kumite/sim/match_state.h"
#include "kumite/sim/model.h"

namespace kumite {

/// The text form of `s`: a header comment (frame, hash), then one line per field.
std::string stateText(const MatchState& s, const Model& model);

/// Parses the text form written by stateText for the same model; every field must be given
/// once. Throws DecodeError naming the line on anything else (unknown or missing keys, bad
/// numbers), and the same range checks as MatchState::fromBytes apply.
MatchState parseStateText(const std::string& text, const Model& model);

/// Reads a state file: MatchState bytes (toBytes, starting "KMST") or the text form.
/// Throws std::runtime_error (unreadable) or DecodeError (malformed), naming the path.
MatchState readStateFile(const std::filesystem::path& path, const Model& model);

/// Writes the text form of `s` to `path` (through a temporary file and a rename).
/// Throws std::runtime_error naming the path on failure.
void writeStateText(const std::filesystem::path& path, const MatchState& s, const Model& model);

}  // namespace kumite
