// The table of MatchState's fields: one walk over the state in toBytes() order that names
// every scalar and hands out a reference to it, used for reading, setting and perturbing.

#include "kumite/sim/state_fields.h"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <variant>

#include "kumite/sim/action.h"

namespace kumite {
namespace {

using Slot = std::variant<double*, std::uint32_t*, std::int32_t*, std::uint16_t*, std::int16_t*, std::uint8_t*, bool*,
                          MatchResult*, HitTarget*>;

double read(const Slot& slot) {
  return std::visit(
      [](auto* p) -> double {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_enum_v<T>)
          return static_cast<double>(static_cast<int>(*p));
        else if constexpr (std::is_same_v<T, bool>)
          return *p ? 1.0 : 0.0;
        else
          return static_cast<double>(*p);
      },
      slot);
}

template <typename T>
bool fits(double v) {
  return v >= static_cast<double>(std::numeric_limits<T>::min()) && v <= static_cast<double>(std::numeric_limits<T>::max());
}

// Writes `v` into the slot; false when the field cannot hold it.
bool write(const Slot& slot, double v) {
  return std::visit(
      [v](auto* p) -> bool {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          *p = v;
          return true;
        } else {
          if (!std::isfinite(v)) return false;
          const double r = std::round(v);
          if constexpr (std::is_same_v<T, bool>) {
            if (r != 0 && r != 1) return false;
            *p = r == 1;
          } else if constexpr (std::is_same_v<T, MatchResult>) {
            if (r < 0 || r > static_cast<int>(MatchResult::Draw)) return false;
            *p = static_cast<MatchResult>(static_cast<int>(r));
          } else if constexpr (std::is_same_v<T, HitTarget>) {
            if (r < 0 || r > static_cast<int>(HitTarget::Chest)) return false;
            *p = static_cast<HitTarget>(static_cast<int>(r));
          } else {
            if (!fits<T>(r)) return false;
            *p = static_cast<T>(r);
          }
          return true;
        }
      },
      slot);
}

struct Named {
  StateField field;
  Slot slot;
};

constexpr const char* kAxis[] = {"x", "y", "z", "w"};

const std::vector<Bone>& bonesOf(const Model* model) {
  static const std::vector<Bone> kNone;
  return model ? model->bones : kNone;
}

// Calls `f(Named)` for every scalar of `s`, in toBytes() order. Without a model the joints
// stay nameless (keys like "f0.joint_pos.3").
template <typename F>
void walkState(MatchState& s, const Model* model, F&& f) {
  auto add = [&](std::string key, std::string path, int fighter, std::string part, std::string quantity, std::string unit,
                 Slot slot) {
    StateField field;
    field.key = std::move(key);
    field.path = std::move(path);
    field.fighter = fighter;
    field.part = std::move(part);
    field.quantity = std::move(quantity);
    field.unit = std::move(unit);
    field.integer = !std::holds_alternative<double*>(slot);
    field.value = read(slot);
    f(Named{std::move(field), slot});
  };
  add("frame", "frame", -1, "", "frame", "", &s.frame);
  add("start_distance", "start_distance", -1, "", "start distance", "m", &s.start_distance);
  add("result", "result", -1, "", "result", "", &s.result);
  for (int fi = 0; fi < 2; ++fi) {
    FighterState& fs = s.fighters[static_cast<std::size_t>(fi)];
    const std::string k = "f" + std::to_string(fi) + ".";
    const std::string p = "fighters[" + std::to_string(fi) + "].";
    add(k + "rail.pos", p + "rail_pos", fi, "rail", "position", "m", &fs.rail_pos);
    add(k + "rail.vel", p + "rail_vel", fi, "rail", "velocity", "m/s", &fs.rail_vel);
    add(k + "crouch.pos", p + "crouch_pos", fi, "crouch", "position", "m", &fs.crouch_pos);
    add(k + "crouch.vel", p + "crouch_vel", fi, "crouch", "velocity", "m/s", &fs.crouch_vel);
    std::size_t c = 0;
    for (const Bone& b : bonesOf(model)) {
      const int n = b.joint == JointType::Ball ? 4 : b.joint == JointType::Hinge ? 1 : 0;
      for (int i = 0; i < n && c < fs.joint_pos.size(); ++i, ++c) {
        const std::string path = p + "joint_pos[" + std::to_string(c) + "]";
        if (n == 4)
          add(k + b.name + ".q." + kAxis[i], path, fi, b.name, std::string("quaternion ") + kAxis[i], "", &fs.joint_pos[c]);
        else
          add(k + b.name + ".angle", path, fi, b.name, "angle", "rad", &fs.joint_pos[c]);
      }
    }
    for (; c < fs.joint_pos.size(); ++c)  // a state that does not fit the model keeps the rest nameless
      add(k + "joint_pos." + std::to_string(c), p + "joint_pos[" + std::to_string(c) + "]", fi, "", "joint coordinate", "",
          &fs.joint_pos[c]);
    auto perDof = [&](const std::string& leaf, const std::string& quantity, const std::string& unit, auto&& slotOf,
                      std::size_t count, const std::string& vec) {
      std::vector<bool> named(count, false);
      for (const Bone& b : bonesOf(model)) {
        const int n = actuatedDof(b.joint);
        for (int i = 0; i < n; ++i) {
          const auto d = static_cast<std::size_t>(b.first_dof + i);
          if (b.first_dof < 0 || d >= count) continue;
          named[d] = true;
          const std::string axis = n == 3 ? std::string(".") + kAxis[i] : "";
          add(k + b.name + "." + leaf + axis, p + vec + "[" + std::to_string(d) + "]", fi, b.name,
              quantity + (n == 3 ? std::string(" ") + kAxis[i] : ""), unit, slotOf(d));
        }
      }
      for (std::size_t d = 0; d < count; ++d)
        if (!named[d])
          add(k + leaf + "." + std::to_string(d), p + vec + "[" + std::to_string(d) + "]", fi, "", quantity, unit, slotOf(d));
    };
    // Velocities and targets are stored by DOF, bone by bone in DOF order (the model gives
    // first_dof in increasing order), so this walk is also toBytes() order.
    perDof(
        "vel", "angular velocity", "rad/s", [&](std::size_t d) { return Slot(&fs.joint_vel[d]); }, fs.joint_vel.size(),
        "joint_vel");
    perDof(
        "target", "target", "1e-4 rad", [&](std::size_t d) { return Slot(&fs.action.target[d]); }, fs.action.target.size(),
        "action.target");
    add(k + "rail.command", p + "action.rail", fi, "rail", "command", "1/1000 of the speed limit", &fs.action.rail);
    add(k + "crouch.command", p + "action.crouch", fi, "crouch", "command", "1/1000 of the speed limit", &fs.action.crouch);
    for (std::size_t h = 0; h < 2; ++h) {
      HandState& hs = fs.hands[h];
      const std::string part = h == 0 ? "left_hand" : "right_hand";
      const std::string hk = k + part + ".";
      const std::string hp = p + "hands[" + std::to_string(h) + "].";
      add(hk + "touching", hp + "touching", fi, part, "touching", "", &hs.touching);
      add(hk + "last_hit_frame", hp + "last_hit_frame", fi, part, "last hit frame", "", &hs.last_hit_frame);
      add(hk + "last_hit_points", hp + "last_hit_points", fi, part, "last hit points", "", &hs.last_hit_points);
      add(hk + "last_hit_target", hp + "last_hit_target", fi, part, "last hit target", "", &hs.last_hit_target);
      add(hk + "last_blocked_frame", hp + "last_blocked_frame", fi, part, "last blocked frame", "", &hs.last_blocked_frame);
    }
    add(k + "score", p + "score", fi, "", "score", "points", &fs.score);
    add(k + "hits", p + "hits", fi, "", "hits", "", &fs.hits);
    for (std::size_t a = 0; a < 2; ++a) {
      const std::string part = a == 0 ? "left_arm" : "right_arm";
      add(k + part + ".weak_until", p + "arm_weak_until[" + std::to_string(a) + "]", fi, part, "weak until frame", "",
          &fs.arm_weak_until[a]);
    }
  }
}

// The slot of `key` in `s`, or throws.
Named find(MatchState& s, const Model& model, const std::string& key) {
  std::optional<Named> found;
  walkState(s, &model, [&](Named n) {
    if (!found && n.field.key == key) found = std::move(n);
  });
  if (!found) throw std::invalid_argument("no state field called '" + key + "' (kumite-desync fields lists them all)");
  return *found;
}

}  // namespace

std::vector<StateField> stateFields(const MatchState& s, const Model& model) { return stateFields(s, &model); }

std::vector<StateField> stateFields(const MatchState& s, const Model* model) {
  std::vector<StateField> out;
  // The walk hands out writable slots; this read-only use never writes through them.
  walkState(const_cast<MatchState&>(s), model, [&](Named n) { out.push_back(std::move(n.field)); });
  return out;
}

std::vector<std::string> stateFieldKeys(const Model& model) {
  std::vector<std::string> out;
  MatchState s = initialState(model);
  walkState(s, &model, [&](Named n) { out.push_back(std::move(n.field.key)); });
  return out;
}

void setStateField(MatchState& s, const Model& model, const std::string& key, double value) {
  const Named n = find(s, model, key);
  if (!write(n.slot, value)) throw std::invalid_argument("field '" + key + "' cannot hold the value " + std::to_string(value));
}

StateField perturbStateField(MatchState& s, const Model& model, const std::string& key, double eps) {
  const Named n = find(s, model, key);
  double step = eps;
  if (n.field.integer && eps != 0) step = std::round(eps) != 0 ? std::round(eps) : (eps > 0 ? 1 : -1);
  if (!write(n.slot, n.field.value + step)) write(n.slot, n.field.value - step);  // a flag or enum at its end moves the other way
  if (n.field.quantity.rfind("quaternion ", 0) == 0) {
    // Renormalize the ball joint's quaternion: the 4 values of the bone end in x, y, z, w.
    const std::string stem = key.substr(0, key.size() - 1);
    std::array<Named, 4> q = {find(s, model, stem + "x"), find(s, model, stem + "y"), find(s, model, stem + "z"),
                              find(s, model, stem + "w")};
    double norm = 0;
    for (const Named& c : q) norm += read(c.slot) * read(c.slot);
    norm = std::sqrt(norm);
    if (norm > 0)
      for (const Named& c : q) write(c.slot, read(c.slot) / norm);
  }
  return find(s, model, key).field;
}

FieldPerturbation parseFieldPerturbation(const std::string& text, const Model& model, bool need_frame) {
  const auto usage = std::string(need_frame ? "FIELD:EPS:FRAME" : "FIELD:EPS[:FRAME]");
  const auto a = text.find(':');
  if (a == std::string::npos || a == 0) throw std::invalid_argument("'" + text + "' is not " + usage);
  const auto b = text.find(':', a + 1);
  FieldPerturbation p;
  p.key = text.substr(0, a);
  const std::string eps = text.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
  const char* end = eps.data() + eps.size();
  auto [pe, ec] = std::from_chars(eps.data(), end, p.eps);
  if (eps.empty() || ec != std::errc() || pe != end || !std::isfinite(p.eps) || p.eps == 0)
    throw std::invalid_argument("'" + eps + "' in '" + text + "' is not a non-zero finite number (EPS of " + usage + ")");
  if (b != std::string::npos) {
    const std::string fr = text.substr(b + 1);
    long long v = -1;
    const char* fend = fr.data() + fr.size();
    auto [pf, ecf] = std::from_chars(fr.data(), fend, v);
    if (fr.empty() || ecf != std::errc() || pf != fend || v < 0 || v > 100'000'000)
      throw std::invalid_argument("'" + fr + "' in '" + text + "' is not a frame from 0 to 100000000 (FRAME of " + usage + ")");
    p.frame = v;
  } else if (need_frame) {
    throw std::invalid_argument("'" + text + "' has no frame: " + usage);
  }
  MatchState probe = initialState(model);
  find(probe, model, p.key);  // throws for an unknown key
  return p;
}

}  // namespace kumite
