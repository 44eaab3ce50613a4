#include "game/hud_tasks.h"

#include <bit>
#include <cmath>
#include <string>

#include "kumite/sim/bytes.h"

namespace kumite {
namespace {

constexpr int kMaxPathMm = 30000;  // kMaxPathCoordinate on the millimetre grid
static_assert(net::kHudBytes == 2 * (1 + 1 + 3 * 4 + 4 + kPathBytes), "the wire's HUD bytes hold two tasks of this layout");

}  // namespace

void writePunchPath(ByteWriter& w, const PunchPath& path) {
  w.u8(path.size);
  for (const auto& p : path.mm)
    for (std::int16_t c : p) w.i16(c);
}

PunchPath readPunchPath(ByteReader& r, const std::string& where) {
  PunchPath path;
  path.size = r.u8();
  if (path.size != 0 && path.size != kPathPoints)
    r.fail(where + ": path size " + std::to_string(path.size) + " is not 0 or " + std::to_string(kPathPoints));
  for (auto& p : path.mm)
    for (std::int16_t& c : p) {
      c = r.i16();
      if (c < -kMaxPathMm || c > kMaxPathMm) r.fail(where + ": path waypoint " + std::to_string(c) + " mm is outside ±30000");
      if (path.size == 0 && c != 0) r.fail(where + ": waypoints without a path (size 0)");
    }
  return path;
}

std::string punchPathProblem(const Task& task) {
  const PunchPath& path = task.path;
  if (path.size != 0 && path.size != kPathPoints)
    return "path size " + std::to_string(path.size) + " is not 0 or " + std::to_string(kPathPoints);
  for (const auto& p : path.mm)
    for (std::int16_t c : p) {
      if (c < -kMaxPathMm || c > kMaxPathMm) return "path waypoint " + std::to_string(c) + " mm is outside ±30000";
      if (path.size == 0 && c != 0) return "path waypoints without a path (size 0)";
    }
  if (path.curved() && task.kind != TaskKind::Punch) return "only a Punch has a path";
  return {};
}

HudBytes encodeHudTasks(const FighterTasks& tasks) {
  ByteWriter w;
  for (const Task& t : tasks) {
    w.u8(static_cast<std::uint8_t>(t.kind));
    w.u8(static_cast<std::uint8_t>(t.target));
    for (int i = 0; i < 3; ++i) w.u32(std::bit_cast<std::uint32_t>(static_cast<float>(t.position[i])));
    w.u32(t.start_frame);
    writePunchPath(w, t.path);
  }
  HudBytes out{};
  std::copy(w.bytes().begin(), w.bytes().end(), out.begin());
  return out;
}

FighterTasks decodeHudTasks(std::span<const std::uint8_t, net::kHudBytes> bytes) {
  ByteReader r(bytes, "HUD tasks");
  FighterTasks tasks{};
  for (std::size_t h = 0; h < tasks.size(); ++h) {
    Task& t = tasks[h];
    const std::string hand = h == 0 ? "left hand" : "right hand";
    const std::uint8_t kind = r.u8();
    if (kind > static_cast<std::uint8_t>(TaskKind::Punch))
      r.fail(hand + ": task kind " + std::to_string(kind) + " is not Null, Move or Punch");
    t.kind = static_cast<TaskKind>(kind);
    const std::uint8_t target = r.u8();
    if (target > static_cast<std::uint8_t>(HitTarget::Chest))
      r.fail(hand + ": task target " + std::to_string(target) + " is not None, Head or Chest");
    t.target = static_cast<HitTarget>(target);
    for (int i = 0; i < 3; ++i) {
      const float p = std::bit_cast<float>(r.u32());
      if (!std::isfinite(p)) r.fail(hand + ": task position is not a finite number");
      t.position[i] = p;
    }
    t.start_frame = r.u32();
    t.path = readPunchPath(r, hand);
    if (t.path.curved() && t.kind != TaskKind::Punch) r.fail(hand + ": only a Punch has a path");
    if (t.kind == TaskKind::Punch && t.target == HitTarget::None) r.fail(hand + ": a Punch needs a target (Head or Chest)");
    if (t.kind != TaskKind::Punch && t.target != HitTarget::None) r.fail(hand + ": only a Punch has a target");
  }
  r.expectEnd();
  return tasks;
}

}  // namespace kumite
