#include "game/spectator_hub.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "game/stream_payload.h"

namespace kumite {
namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

std::string rate(std::uint64_t bytes, double s) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.2f kB/s", s > 0 ? double(bytes) / s / 1000 : 0.0);
  return buf;
}

}  // namespace

SpectatorHub::SpectatorHub(const Model& model, const SpectatorHubConfig& config, SendTo send, Drop drop)
    : model_(model), config_(config), send_(std::move(send)), drop_(std::move(drop)) {}

void SpectatorHub::join(net::PeerId id, const std::string& name, const std::string& address, double now_s) {
  net::Send send = [this, id](const net::Message& m) { return send_(id, m); };
  auto [it, fresh] = spectators_.try_emplace(id, Spectator{net::SpectatorChannel(send, name, address, now_s), nullptr});
  if (!fresh) return;
  ++totals_.served;
  totals_.most_at_once = std::max(totals_.most_at_once, count());
  log_.push_back("spectator '" + name + "' is watching from " + address + " (" + std::to_string(count()) + " watching, " +
                 seconds(config_.delay_s) + " behind live)");
  if (started_) startStream(it->second, now_s);
  announce();
}

void SpectatorHub::leave(net::PeerId id, const std::string& why, double now_s) {
  const auto it = spectators_.find(id);
  if (it == spectators_.end()) return;
  const net::SpectatorFigures f = it->second.channel.figures(now_s);
  totals_.finished.push_back(f);
  log_.push_back("spectator '" + f.name + "' left (" + why + ") after " + seconds(f.seconds) + ": " +
                 rate(f.payload_bytes, f.seconds) + " of stream sent, " + std::to_string(f.snapshots) + " snapshot(s)" +
                 (f.ignored ? ", " + std::to_string(f.ignored) + " message(s) ignored" : ""));
  spectators_.erase(it);
  announce();
}

void SpectatorHub::onMessage(net::PeerId id, const net::Message& m, double now_s) {
  const auto it = spectators_.find(id);
  if (it == spectators_.end()) return;
  Spectator& s = it->second;
  if (const auto* ack = std::get_if<net::StreamAck>(&m)) {
    if (s.channel.receive(*ack) && s.builder && now_s - s.last_resync_s >= config_.min_resync_s) {
      // Its state drifted: a new snapshot of the newest released state repairs it.
      s.last_resync_s = now_s;
      ++totals_.resyncs;
      log_.push_back("spectator '" + s.channel.figures(now_s).name + "' reports drift at frame " + std::to_string(ack->frame) +
                     "; sending a snapshot of frame " + std::to_string(released_.frame));
      startStream(s, now_s);
    }
    return;
  }
  if (std::holds_alternative<net::Bye>(m)) return;  // its goodbye: the disconnect follows
  const net::MessageType type = net::typeOf(m);
  ++totals_.ignored;
  if (s.channel.ignore(type))
    log_.push_back("ignored " + std::string(net::messageName(type)) + " from spectator '" + s.channel.figures(now_s).name +
                   "': a spectator can only watch (further ones are counted, not logged)");
}

void SpectatorHub::start(const StreamHeader& header, const MatchState& start, double now_s) {
  header_ = header;
  released_ = start;
  in_force_ = StreamControl{start.frame, header.game_speed, header.paused};
  started_ = true;
  if (sink_) {
    sink_builder_ = std::make_unique<StreamBuilder>(model_, header_, start, config_.published);
    feedSink();
  }
  for (auto& [id, s] : spectators_) startStream(s, now_s);
  announced_ = -1;  // the opponent has just arrived: tell it who watches
  announce();
}

void SpectatorHub::played(const std::array<Action, 2>& actions, const std::array<FighterTasks, 2>& tasks, const MatchState& after,
                          double now_s) {
  if (!started_ || ended_) return;
  held_.push_back({now_s, Frame{actions, tasks, after}});
}

void SpectatorHub::control(const StreamControl& c, double now_s) {
  if (started_ && !ended_) held_.push_back({now_s, c});
}

void SpectatorHub::desync(const StreamDesync& d, double now_s) {
  if (started_ && !ended_) held_.push_back({now_s, d});
}

void SpectatorHub::end(const StreamEnd& e, double now_s) {
  if (!started_ || ended_) return;
  ended_ = true;
  // The agreed end may lie before frames this host already stepped (it rolls back to it).
  std::erase_if(held_, [&](const Held& h) {
    const auto* f = std::get_if<Frame>(&h.item);
    return f && f->after.frame > e.final_frame;
  });
  held_.push_back({now_s, e});
}

void SpectatorHub::release(const Item& item) {
  if (const auto* f = std::get_if<Frame>(&item)) {
    released_ = f->after;
    // Frames come in order; one past a rolled-back end (rare, --spectator-delay 0) is left out.
    if (sink_builder_ && f->after.frame == sink_builder_->frame() + 1) sink_builder_->addFrame(f->actions, f->tasks, f->after);
    for (auto& [id, s] : spectators_)
      if (s.builder) s.builder->addFrame(f->actions, f->tasks, f->after);
  } else if (const auto* c = std::get_if<StreamControl>(&item)) {
    in_force_ = *c;
    if (sink_builder_) sink_builder_->addControl(*c);
    for (auto& [id, s] : spectators_)
      if (s.builder) s.builder->addControl(*c);
  } else if (const auto* d = std::get_if<StreamDesync>(&item)) {
    if (sink_builder_) sink_builder_->addDesync(*d);
    for (auto& [id, s] : spectators_)
      if (s.builder) s.builder->addDesync(*d);
  } else if (const auto* e = std::get_if<StreamEnd>(&item)) {
    end_ = *e;
    if (sink_builder_) sink_builder_->finish(*e);
    for (auto& [id, s] : spectators_)
      if (s.builder) s.builder->finish(*e);
  }
}

void SpectatorHub::startStream(Spectator& s, double now_s) {
  s.builder = std::make_unique<StreamBuilder>(model_, header_, released_, config_.stream);
  // The header tells the speed at frame 0; a late start needs the control in force now.
  if (released_.frame > 0) s.builder->addControl(in_force_);
  if (end_) s.builder->finish(*end_);
  s.channel.countSnapshot();
  send(s, now_s);
}

void SpectatorHub::send(Spectator& s, double now_s) {
  for (const StreamEntry& e : s.builder->take()) {
    if (std::holds_alternative<StreamHeader>(e)) {
      if (s.header_sent) continue;  // a resync needs only the snapshot
      s.header_sent = true;
    }
    const std::uint32_t end_frame = std::holds_alternative<StreamFrames>(e)     ? std::get<StreamFrames>(e).endFrame()
                                    : std::holds_alternative<StreamSnapshot>(e) ? std::get<StreamSnapshot>(e).frame
                                                                                : s.channel.sentFrame();
    StreamPayload p = packStreamEntry(e);
    s.channel.send(p.encoding, std::move(p.bytes), end_frame, now_s);
  }
}

void SpectatorHub::pump(double now_s) {
  while (!held_.empty() && now_s - held_.front().at_s >= config_.delay_s) {
    release(held_.front().item);
    held_.pop_front();
  }
  feedSink();
  std::vector<net::PeerId> behind;
  for (auto& [id, s] : spectators_) {
    if (s.builder) send(s, now_s);
    if (s.channel.lagSeconds(now_s) > config_.max_lag_s) behind.push_back(id);
  }
  for (net::PeerId id : behind) {
    const std::string why = "it acknowledged nothing for " + seconds(config_.max_lag_s) + "; the players were not held up";
    ++totals_.dropped;
    log_.push_back("dropped spectator '" + spectators_.at(id).channel.figures(now_s).name + "': it fell behind");
    leave(id, "dropped: " + why, now_s);
    drop_(id, "fell behind the stream: " + why);
  }
}

void SpectatorHub::feedSink() {
  if (!sink_builder_) return;
  for (const StreamEntry& e : sink_builder_->take()) sink_->put(e);
}

bool SpectatorHub::drained() const {
  if (spectators_.empty() && !sink_builder_) return true;
  if (!end_) return false;
  return std::all_of(spectators_.begin(), spectators_.end(), [](const auto& kv) { return kv.second.channel.allAcknowledged(); });
}

void SpectatorHub::announce() {
  if (announced_ == count()) return;
  announced_ = count();
  const net::Audience a{static_cast<std::uint16_t>(std::min(count(), 0xffff)),
                        static_cast<std::uint32_t>(std::lround(config_.delay_s * 1000))};
  for (auto& [id, s] : spectators_) send_(id, a);
  send_(0, a);  // 0: the opponent
}

SpectatorTotals SpectatorHub::totals(double now_s) const {
  SpectatorTotals t = totals_;
  for (const auto& [id, s] : spectators_) t.finished.push_back(s.channel.figures(now_s));
  return t;
}

}  // namespace kumite
