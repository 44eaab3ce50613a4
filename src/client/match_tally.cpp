#include "client/match_tally.h"

#include <algorithm>

namespace kumite::client {

void MatchTally::reset() { *this = MatchTally(); }

bool MatchTally::add(const Hit& h) {
  const std::uint64_t key = (std::uint64_t(h.frame) << 2) | std::uint64_t((h.fighter & 1) * 2 + (h.hand & 1));
  if (!seen_.insert(key).second) return false;
  // Hits come in frame order, except those of one frame; keep the list sorted anyway.
  const auto at =
      std::upper_bound(hits_.begin(), hits_.end(), h.frame, [](std::uint32_t f, const Hit& x) { return f < x.frame; });
  hits_.insert(at, h);
  last_frame_ = std::max(last_frame_, h.frame);
  return true;
}

void MatchTally::reached(std::uint32_t frame) { last_frame_ = std::max(last_frame_, frame); }

HandTally MatchTally::of(int fighter, HitTarget target, int hand) const {
  HandTally t;
  for (const Hit& h : hits_)
    if (h.fighter == fighter && h.target == target && h.hand == hand) {
      ++t.hits;
      t.points += h.points;
    }
  return t;
}

int MatchTally::points(int fighter) const {
  int p = 0;
  for (const Hit& h : hits_)
    if (h.fighter == fighter) p += h.points;
  return p;
}

std::optional<Hit> MatchTally::strongest() const {
  std::optional<Hit> best;
  for (const Hit& h : hits_)
    if (!best || h.points > best->points || (h.points == best->points && h.speed > best->speed)) best = h;
  return best;
}

std::vector<ScorePoint> MatchTally::timeline() const {
  std::vector<ScorePoint> line{{0, 0, 0}};
  for (const Hit& h : hits_) {
    ScorePoint p = line.back();
    p.frame = h.frame;
    (h.fighter == 0 ? p.first : p.second) += h.points;
    if (line.back().frame == p.frame)
      line.back() = p;  // two hits in one frame: one step
    else
      line.push_back(p);
  }
  if (line.back().frame < last_frame_) {
    ScorePoint end = line.back();
    end.frame = last_frame_;
    line.push_back(end);
  }
  return line;
}

}  // namespace kumite::client
