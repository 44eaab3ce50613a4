#include "client/hit_sound.h"

#include <SFML/Audio/Sound.hpp>
#include <SFML/Audio/SoundBuffer.hpp>
#include <SFML/System/Err.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fcntl.h>
#include <numbers>
#include <sstream>
#include <unistd.h>

#include "kumite/sim/scenario.h"

namespace kumite::client {
namespace {

// Runs `f` with the process's stderr (fd 2) sent to /dev/null: without a sound card, ALSA and
// OpenAL Soft print pages of device errors straight to fd 2 while SFML looks for a device.
template <class F>
void withStderrSilenced(F&& f) {
  std::fflush(stderr);
  const int saved = dup(2);
  const int null = open("/dev/null", O_WRONLY);
  if (saved >= 0 && null >= 0) dup2(null, 2);
  f();
  std::fflush(stderr);
  if (saved >= 0 && null >= 0) dup2(saved, 2);
  if (saved >= 0) close(saved);
  if (null >= 0) close(null);
}

}  // namespace

std::vector<std::int16_t> synthHit(double strength, unsigned sample_rate, std::uint64_t seed) {
  strength = std::clamp(strength, 0.0, 1.0);
  const double rate = std::max(8000u, sample_rate);
  const auto n = static_cast<std::size_t>(0.32 * rate);
  std::vector<std::int16_t> out(n);
  // Heavier hits: lower, longer thump and more noise.
  const double f0 = 190 - 70 * strength, f1 = 55;
  const double body_tau = 0.045 + 0.045 * strength, noise_tau = 0.010 + 0.010 * strength;
  const double amplitude = 0.35 + 0.55 * strength;
  double phase = 0, lowpassed = 0;
  std::uint64_t h = mix64(seed);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) / rate;
    const double f = f1 + (f0 - f1) * std::exp(-t / 0.03);
    phase += 2 * std::numbers::pi * f / rate;
    h = mix64(h);
    const double white = static_cast<double>(h >> 11) * 0x1.0p-52 - 1;
    lowpassed += (white - lowpassed) * (0.25 + 0.35 * strength);  // darker noise for light hits
    const double attack = std::min(1.0, t / 0.002);               // no click at the start
    const double v = attack * (std::sin(phase) * std::exp(-t / body_tau) + 0.6 * lowpassed * std::exp(-t / noise_tau));
    out[i] = static_cast<std::int16_t>(std::lround(std::clamp(amplitude * v, -1.0, 1.0) * 32000));
  }
  return out;
}

struct HitSounds::Impl {
  static constexpr unsigned kRate = 44100;
  std::array<sf::SoundBuffer, 3> buffers;  // light, medium, heavy
  std::array<sf::Sound, 6> voices;         // several hits may overlap
  std::size_t next = 0;
};

HitSounds::HitSounds(bool enabled) {
  if (!enabled) {
    problem_ = "muted";
    return;
  }
  // SFML reports a missing audio device on sf::err() and carries on; catch its words so the
  // player gets one clear line instead, and play silent. Everything made while looking is
  // destroyed while still silenced: without a device, SFML's destructors complain too.
  std::ostringstream log;
  withStderrSilenced([&] {
    std::streambuf* old = sf::err().rdbuf(log.rdbuf());
    auto impl = std::make_unique<Impl>();
    bool ok = true;
    for (std::size_t i = 0; i < impl->buffers.size(); ++i) {
      const auto s = synthHit(0.2 + 0.4 * double(i), Impl::kRate, 17 + i);
      ok = ok && impl->buffers[i].loadFromSamples(s.data(), s.size(), 1, Impl::kRate);
    }
    if (ok && log.str().find("ailed") == std::string::npos) impl_ = std::move(impl);
    impl.reset();
    sf::err().rdbuf(old);
  });
  if (!impl_) {
    const std::string said = log.str();
    problem_ = said.empty() ? "the audio device could not be used" : said.substr(0, said.find('\n'));
  }
}

HitSounds::~HitSounds() = default;

void HitSounds::setVolume(int percent) { volume_ = static_cast<float>(std::clamp(percent, 0, 100)) / 100.f; }

void HitSounds::play(int points, bool by_local) {
  if (!impl_) return;
  const std::size_t which = points >= 7 ? 2 : points >= 4 ? 1 : 0;
  sf::Sound& v = impl_->voices[impl_->next];
  impl_->next = (impl_->next + 1) % impl_->voices.size();
  v.setBuffer(impl_->buffers[which]);
  v.setVolume((by_local ? 100.f : 70.f) * volume_);
  v.setPitch(by_local ? 1.0f : 0.85f);
  v.play();
}

}  // namespace kumite::client
