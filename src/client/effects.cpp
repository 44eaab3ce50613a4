#include "client/effects.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kumite/sim/scenario.h"

namespace kumite::client {
namespace {

constexpr double kGravity = -3.0;  // m/s²: gentle, so sparks hang in the air a moment
constexpr double kFlashSeconds = 0.25;

}  // namespace

double Popup::alpha() const {
  const double t = age / life;
  return t < 0.7 ? 1.0 : std::max(0.0, 1 - (t - 0.7) / 0.3);
}

void Effects::hit(const Eigen::Vector3d& where, int points, const Rgb& spark, const Rgb& text, std::uint64_t seed) {
  const int strength = std::clamp(points, 1, 10);
  const int count = 12 + 3 * strength;
  for (int i = 0; i < count; ++i) {
    const std::uint64_t h = mix64(seed * 1000003 + static_cast<std::uint64_t>(i));
    const double a = 2 * std::numbers::pi * unitOfHash(h), z = 2 * unitOfHash(mix64(h)) - 1;
    const double speed = (0.4 + 1.4 * unitOfHash(mix64(h + 1))) * (0.6 + 0.06 * strength);
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    Particle p;
    p.position = where;
    p.velocity = speed * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), std::abs(z) * 0.8 + 0.2);
    p.life = 0.45 + 0.4 * unitOfHash(mix64(h + 2));
    p.colour = spark;
    particles_.push_back(p);
  }
  Popup pop;
  pop.anchor = where;
  pop.points = points;
  pop.colour = text;
  popups_.push_back(pop);
  flash_ = std::max(flash_, 0.12 + 0.03 * strength);
}

void Effects::blocked(const Eigen::Vector3d& where, const Rgb& text) {
  Popup pop;
  pop.anchor = where;
  pop.points = 0;
  pop.colour = text;
  pop.life = 0.9;
  popups_.push_back(pop);
}

std::vector<std::pair<int, int>> BlockWatch::update(const MatchState& state) {
  std::vector<std::pair<int, int>> out;
  const bool fresh = state.frame < frame_;
  frame_ = state.frame;
  for (std::size_t f = 0; f < 2; ++f)
    for (std::size_t h = 0; h < 2; ++h) {
      const std::int32_t at = state.fighters[f].hands[h].last_blocked_frame;
      if (!fresh && at > seen_[f][h]) out.emplace_back(static_cast<int>(f), static_cast<int>(h));
      seen_[f][h] = at;
    }
  return out;
}

void Effects::update(double wall_seconds) {
  const double dt = std::max(0.0, wall_seconds);
  for (Particle& p : particles_) {
    p.age += dt;
    p.velocity.z() += kGravity * dt;
    p.position += p.velocity * dt;
    p.position.z() = std::max(p.position.z(), 0.005);
  }
  std::erase_if(particles_, [](const Particle& p) { return p.age >= p.life; });
  for (Popup& p : popups_) p.age += dt;
  std::erase_if(popups_, [](const Popup& p) { return p.age >= p.life; });
  flash_ = std::max(0.0, flash_ - dt * (0.42 / kFlashSeconds));
}

void Effects::clear() {
  particles_.clear();
  popups_.clear();
  flash_ = 0;
}

}  // namespace kumite::client
