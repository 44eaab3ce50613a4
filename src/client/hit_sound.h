#pragma once
// Hit sounds made in code (no audio files to ship): a low thump whose weight follows the
// points of the hit. No sound device, or --mute, is never an error: the match plays silent.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace kumite::client {

/// Samples (mono, 16-bit) of a hit of `strength` in [0, 1]: a falling sine thump under a
/// short noise burst, decaying within about 0.3 s. Pure: the same arguments give the same
/// samples.
std::vector<std::int16_t> synthHit(double strength, unsigned sample_rate, std::uint64_t seed);

/// Plays hit sounds through SFML's audio, if a device can be opened.
class HitSounds {
 public:
  /// `enabled` false never opens the audio device (--mute).
  explicit HitSounds(bool enabled);
  ~HitSounds();
  HitSounds(const HitSounds&) = delete;
  HitSounds& operator=(const HitSounds&) = delete;

  /// True if sounds can play.
  bool available() const { return impl_ != nullptr; }
  /// Why not, if not ("muted", the device error).
  const std::string& problem() const { return problem_; }
  /// Plays the sound of a hit of `points` (1 to 10); `by_local` (a hit the player scored)
  /// plays louder and higher than a hit taken, so the two sound apart.
  void play(int points, bool by_local);
  /// Sets the volume of every later sound, 0 to 100 % (--volume, the settings file).
  void setVolume(int percent);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string problem_;
  float volume_ = 1;  // 0..1
};

}  // namespace kumite::client
