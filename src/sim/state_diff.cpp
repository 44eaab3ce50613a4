// Field-by-field differences of two states, through the one field table; and the drift
// between two states measured on the bodies.

#include "kumite/sim/state_diff.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>

#include "kumite/sim/world.h"

namespace kumite {
namespace {

std::string number(double v, bool integer) {
  char buf[48];
  std::snprintf(buf, sizeof buf, integer ? "%.0f" : "%.17g", v);
  return buf;
}

// Differences of the fields both states have, matched by path.
std::vector<FieldDifference> differences(const std::vector<StateField>& fa, const std::vector<StateField>& fb) {
  std::map<std::string, const StateField*> by_path;
  for (const StateField& f : fb) by_path[f.path] = &f;
  std::vector<FieldDifference> out;
  for (const StateField& f : fa) {
    const auto it = by_path.find(f.path);
    if (it == by_path.end()) continue;
    // Bit-for-bit: -0.0 and 0.0 hash differently, so they differ here too.
    if (std::bit_cast<std::uint64_t>(f.value) != std::bit_cast<std::uint64_t>(it->second->value) || f.value != it->second->value)
      out.push_back({f, it->second->value});
  }
  std::stable_sort(out.begin(), out.end(), [](const FieldDifference& x, const FieldDifference& y) {
    if (x.field.integer != y.field.integer) return x.field.integer;
    return x.size() > y.size();
  });
  return out;
}

void countDifferences(const MatchState& a, const MatchState& b, std::vector<FieldDifference>& out) {
  for (int i = 0; i < 2; ++i) {
    const auto& x = a.fighters[static_cast<std::size_t>(i)];
    const auto& y = b.fighters[static_cast<std::size_t>(i)];
    const std::string p = "f" + std::to_string(i) + ".";
    auto count = [&](const char* name, std::size_t n, std::size_t m) {
      if (n == m) return;
      FieldDifference d;
      d.field.key = p + name;
      d.field.path = "fighters[" + std::to_string(i) + "]." + name;
      d.field.fighter = i;
      d.field.quantity = "count";
      d.field.integer = true;
      d.field.value = static_cast<double>(n);
      d.other = static_cast<double>(m);
      out.insert(out.begin(), d);
    };
    count("joint_pos.count", x.joint_pos.size(), y.joint_pos.size());
    count("joint_vel.count", x.joint_vel.size(), y.joint_vel.size());
  }
}

}  // namespace

double FieldDifference::size() const { return std::abs(other - field.value); }

std::vector<FieldDifference> stateDifferences(const MatchState& a, const MatchState& b, const Model& model) {
  std::vector<FieldDifference> out = differences(stateFields(a, model), stateFields(b, model));
  countDifferences(a, b, out);
  return out;
}

std::string describeDifference(const FieldDifference& d) {
  const StateField& f = d.field;
  std::string where;
  if (f.fighter >= 0) where = "fighter " + std::to_string(f.fighter);
  if (!f.part.empty()) where += (where.empty() ? "" : ", ") + f.part;
  where += (where.empty() ? "" : ", ") + f.quantity;
  char diff[48];
  std::snprintf(diff, sizeof diff, f.integer ? "%+.0f" : "%+.3g", d.other - f.value);
  return f.key + " (" + where + "): " + number(f.value, f.integer) + " vs " + number(d.other, f.integer) + " (diff " + diff +
         (f.unit.empty() ? "" : " " + f.unit) + ")";
}

std::vector<std::string> describeDifferences(const MatchState& a, const MatchState& b, const Model& model,
                                             std::size_t max_lines) {
  const std::vector<FieldDifference> d = stateDifferences(a, b, model);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < d.size() && i < max_lines; ++i) out.push_back(describeDifference(d[i]));
  if (d.size() > max_lines) out.push_back("... and " + std::to_string(d.size() - max_lines) + " more fields");
  return out;
}

// The summary form without a model (declared in match_state.h): one line per C++ member,
// "fighters[1].joint_vel: 3 values, max |diff| 1.2e-09" for arrays, "name: x vs y (diff d)"
// for scalars; largest first, as above.
std::vector<std::string> describeDifferences(const MatchState& a, const MatchState& b) {
  std::vector<FieldDifference> d = differences(stateFields(a, nullptr), stateFields(b, nullptr));
  countDifferences(a, b, d);
  struct Group {
    std::string name;
    int count = 0;
    bool array = false;
    const FieldDifference* worst = nullptr;
  };
  std::vector<Group> groups;
  for (const FieldDifference& x : d) {
    std::string name = x.field.path;
    const bool array = !name.empty() && name.back() == ']';
    if (array) name = name.substr(0, name.rfind('['));
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return g.name == name; });
    if (it == groups.end()) it = groups.insert(groups.end(), Group{name, 0, array, &x});
    ++it->count;
    if (x.size() > it->worst->size()) it->worst = &x;
  }
  std::vector<std::string> out;
  for (const Group& g : groups) {
    char buf[200];
    if (g.array)
      std::snprintf(buf, sizeof buf, "%s: %d value%s, max |diff| %.3g", g.name.c_str(), g.count, g.count == 1 ? "" : "s",
                    g.worst->size());
    else
      std::snprintf(buf, sizeof buf, "%s: %.17g vs %.17g (diff %.3g)", g.name.c_str(), g.worst->field.value, g.worst->other,
                    g.worst->other - g.worst->field.value);
    out.emplace_back(buf);
  }
  return out;
}

DriftSize driftSize(const MatchState& a, const MatchState& b, const Model& model) {
  DriftSize out;
  if (a.fighters[0].joint_pos.size() != b.fighters[0].joint_pos.size() ||
      a.fighters[1].joint_pos.size() != b.fighters[1].joint_pos.size())
    return out;
  World wa(model), wb(model);
  wa.load(a);
  wb.load(b);
  for (int f = 0; f < 2; ++f)
    for (int i = 0; i < static_cast<int>(model.bones.size()); ++i) {
      const double dp = (wa.boneCenter(f, i) - wb.boneCenter(f, i)).norm() * 1000;
      const double dv = (wa.boneVelocity(f, i).linear - wb.boneVelocity(f, i).linear).norm() * 1000;
      const std::string where = "fighter " + std::to_string(f) + " " + model.bones[static_cast<std::size_t>(i)].name;
      if (dp > out.position_mm) {
        out.position_mm = dp;
        out.position_where = where;
      }
      if (dv > out.velocity_mm_s) {
        out.velocity_mm_s = dv;
        out.velocity_where = where;
      }
    }
  return out;
}

}  // namespace kumite
