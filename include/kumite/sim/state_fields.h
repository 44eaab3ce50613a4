#pragma once
// Every scalar of a MatchState, one by one, with a name a person can read: the one table of
// the state's fields that the text form (state_text.h), the field-by-field differences
// (state_diff.h), the debug perturbations (--debug-perturb, kumite-desync --inject) and the
// range checks of decoded states (state_validation.h) all walk. A field added to MatchState
// must be added here too; a test checks that the table covers every byte of toBytes().

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kumite/sim/match_state.h"
#include "kumite/sim/model.h"

namespace kumite {

/// Where a scalar of a MatchState lives and what it means.
struct StateField {
  /// The field's name everywhere (text form, --inject, --debug-perturb), e.g.
  /// "f1.upper_arm_r.vel.y", "f0.rail.pos", "f0.left_hand.touching", "frame".
  std::string key;
  /// The C++ path of the value in MatchState, e.g. "fighters[1].joint_vel[7]".
  std::string path;
  int fighter = -1;      ///< 0 or 1; -1 for the match's own fields (frame, start_distance, result)
  std::string part;      ///< "rail", "crouch", a bone name, "left_hand"/"right_hand", or "" for the fighter or match
  std::string quantity;  ///< readable: "quaternion x", "angular velocity y", "target", "score", ...
  std::string unit;      ///< "m", "m/s", "rad", "rad/s", "" for counts and flags
  bool integer = false;  ///< true: an integer, flag or enum (perturbations round to whole steps)
  double value = 0;      ///< the value, as a double (enums and flags as their numbers)
};

/// Every scalar field of `s`, in toBytes() order. Bones are named from `model`, whose joint
/// layout `s` must have (joint_pos/joint_vel sizes as the model's).
std::vector<StateField> stateFields(const MatchState& s, const Model& model);
/// The same without a model (null): joints are named by index ("f0.joint_pos.3"); the paths
/// are the same as with one.
std::vector<StateField> stateFields(const MatchState& s, const Model* model);

/// The keys of every field of a state of `model`, in order.
std::vector<std::string> stateFieldKeys(const Model& model);

/// Sets the field `key` of `s` to `value` (integers are rounded, flags and enums checked).
/// Throws std::invalid_argument for an unknown key or a value the field cannot hold.
void setStateField(MatchState& s, const Model& model, const std::string& key, double value);

/// Adds `eps` to the field `key` of `s`, as a debug fault. A quaternion component is changed
/// and the quaternion renormalized (the state stays loadable); integers move by round(eps)
/// (at least 1 when eps is not 0). Returns the field after the change. Throws
/// std::invalid_argument for an unknown key.
StateField perturbStateField(MatchState& s, const Model& model, const std::string& key, double eps);

/// A perturbation parsed from "KEY:EPS" (the peers' --debug-perturb) or "KEY:EPS:FRAME".
struct FieldPerturbation {
  std::string key;
  double eps = 0;
  std::int64_t frame = -1;  ///< -1 when not given
};

/// Parses "KEY:EPS[:FRAME]"; with `need_frame` the frame is required. Checks the key against
/// `model`'s fields. Throws std::invalid_argument with a readable reason.
FieldPerturbation parseFieldPerturbation(const std::string& text, const Model& model, bool need_frame);

}  // namespace kumite
