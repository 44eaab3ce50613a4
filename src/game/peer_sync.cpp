// PeerSession's hash checks, desync repair and ending (DESIGN.md, "Lockstep over ENet"): every
// H frames both peers exchange the hash of a confirmed frame; on a mismatch the host sends its
// snapshot and the joiner loads it and replays the confirmed actions since. The match ends on
// a frame both peers hashed alike: whoever stops first sends its final hash, the other answers
// with its own of that frame, and the goodbye follows only once they agree.

#include <algorithm>
#include <cmath>
#include <ctime>

#include "game/hud_tasks.h"
#include "game/peer_session_impl.h"
#include "game/replay_folder.h"
#include "kumite/sim/hash.h"
#include "kumite/sim/state_diff.h"
#include "kumite/sim/state_text.h"

namespace kumite {
namespace {

using Clock = PeerClock;
using namespace std::chrono_literals;

constexpr auto kLinger = 1500ms;  // wait this long for a goodbye to be delivered

std::string hex(std::uint64_t h) { return hashHex(h); }

std::string join(const std::vector<std::string>& parts, const char* sep) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : sep) + p;
  return out;
}

}  // namespace

// Records and sends this peer's hash of `s` when the frame is checked: every H frames, the
// frames the opponent asked about (its end) and this peer's own end.
void PeerMatch::hashFrame(const MatchState& s) {
  const bool periodic = s.frame % hashInterval() == 0;
  const bool asked = hash_requests_.erase(s.frame) > 0;
  if (!periodic && !asked && !(end_frame_ && *end_frame_ == s.frame)) return;
  sendHash(s.frame, s.hash(model_));
}

void PeerMatch::sendHash(std::uint32_t frame, std::uint64_t h) {
  hashes_.recordOwn(frame, h);
  sent_hashes_.insert(frame);
  link_.send(net::StateHash{frame, h});
  judge();
}

void PeerMatch::judge() {
  for (const net::HashEvent& ev : hashes_.judge()) {
    if (ev.kind == net::HashEvent::Kind::Mismatch && ev.new_desync) onDesync(ev);
    if (ev.kind == net::HashEvent::Kind::Corrected && config_.host) onHostCorrected(ev);
  }
  maybeConclude();
}

void PeerMatch::onDesync(const net::HashEvent& ev) {
  open_frame_ = ev.frame;
  open_since_ = Clock::now();
  std::string text = "desync at frame " + std::to_string(ev.frame) + " (seen at frame " + std::to_string(cur_.frame) +
                     "): hash here " + hex(ev.own) + ", opponent's " + hex(ev.peer);
  if (config_.host)
    text += "; sending the host's snapshot";
  else
    text += "; waiting for the host's snapshot";
  logDesync(ev.frame, text);
  ctx_.event(SessionEvent::Kind::DesyncDetected, text, ev.frame);
  if (const MatchState* s = stateAt(ev.frame)) dumpState(*s, config_.host ? "host" : "join");
  if (config_.host) {
    sendSnapshot(ev.frame);
    ctx_.hub->desync({ev.frame, text.substr(0, kMaxStreamTextBytes)}, ctx_.nowS());
  }
}

// --dump-dir: DIR/desync-<frame>-<whose>.txt, the text form (kumite-desync diff reads it).
void PeerMatch::dumpState(const MatchState& s, const std::string& whose) {
  if (config_.dump_dir.empty()) return;
  const std::string path = config_.dump_dir + "/desync-" + std::to_string(s.frame) + "-" + whose + ".txt";
  try {
    writeStateText(path, s, model_);
    message("state of frame " + std::to_string(s.frame) + " written to " + path);
  } catch (const std::exception& e) {
    message(std::string("could not write the desync dump: ") + e.what());
  }
}

void PeerMatch::logDesync(std::uint32_t frame, const std::string& text) {
  desyncs_.push_back({frame, text});
  ctx_.sum.desync_log.push_back(text);
}

void PeerMatch::sendSnapshot(std::uint32_t frame) {
  if (!config_.send_snapshots)
    return message("debug: no snapshot sent for frame " + std::to_string(frame) + " (snapshots are off)");
  const MatchState* s = stateAt(frame);
  if (!s) {
    message("cannot correct the desync: the state of frame " + std::to_string(frame) + " is no longer kept");
    return;
  }
  net::Snapshot snap;
  snap.frame = frame;
  snap.state = s->toBytes(model_);
  if (link_.send(snap)) ++ctx_.sum.snapshots_sent;
  keepInRecord(*s);
}

void PeerMatch::recordCorrection(std::uint32_t frame, const std::string& how) {
  const double ms = open_frame_ ? msSince(open_since_) : 0.0;
  const double frames = double(cur_.frame) - double(open_frame_.value_or(frame));
  correction_ms_sum_ += ms;
  correction_frames_sum_ += frames;
  ctx_.sum.correction_ms_max = std::max(ctx_.sum.correction_ms_max, ms);
  const int n = hashes_.corrected();
  ctx_.sum.correction_ms_mean = correction_ms_sum_ / n;
  ctx_.sum.correction_frames_mean = correction_frames_sum_ / n;
  const std::string text = "desync of frame " + std::to_string(open_frame_.value_or(frame)) + " corrected at frame " +
                           std::to_string(cur_.frame) + " (" + std::to_string(static_cast<int>(std::lround(ms))) + " ms): " + how;
  logDesync(frame, text);
  ctx_.event(SessionEvent::Kind::DesyncCorrected, text, frame);
  open_frame_.reset();
}

void PeerMatch::onHostCorrected(const net::HashEvent& ev) {
  recordCorrection(ev.frame, "the joiner's hash of frame " + std::to_string(ev.frame) + " matches again");
}

void PeerMatch::onStateHash(const net::StateHash& h) {
  keepEndingAlive();
  hashes_.recordPeer(h.frame, h.hash);
  // A frame off the H grid is the opponent's end: answer it, now or once we get there.
  if (h.frame % hashInterval() != 0 && !sent_hashes_.contains(h.frame)) {
    if (h.frame <= cur_.frame) {
      if (const MatchState* s = stateAt(h.frame)) sendHash(h.frame, s->hash(model_));
    } else {
      hash_requests_.insert(h.frame);
    }
  }
  judge();
}

void PeerMatch::onSnapshot(const net::Snapshot& snap) {
  if (config_.host) return message("ignored a snapshot from the joiner (only the host's state is canonical)");
  MatchState s;
  try {
    s = MatchState::fromBytes(snap.state, model_);
  } catch (const DecodeError& e) {
    return protocolError(std::string("the host's snapshot could not be decoded: ") + e.what());
  }
  if (s.frame != snap.frame)
    return protocolError("the host's snapshot of frame " + std::to_string(snap.frame) + " holds frame " +
                         std::to_string(s.frame));
  const MatchState* mine = stateAt(snap.frame);
  if (!mine || snap.frame > cur_.frame)
    return message("ignored the host's snapshot of frame " + std::to_string(snap.frame) + ": this peer is at frame " +
                   std::to_string(cur_.frame));
  ++ctx_.sum.snapshots_received;
  const std::vector<std::string> diffs = describeDifferences(*mine, s, model_, 4);
  if (!open_frame_) dumpState(*mine, "join");  // else written when this peer found the desync
  dumpState(s, "host-snapshot");
  // Replay the confirmed actions since the snapshot's frame on the host's state.
  const std::uint32_t until = cur_.frame;
  world_.load(s);
  prev_ = s;
  MatchState now = s;
  remember(now);
  keepInRecord(s);
  for (std::uint32_t f = snap.frame; f < until; ++f) {
    const auto& a = finished_.at(f).actions;
    if (!world_.step(a[0], a[1]).stepped) break;
    prev_ = now;
    now = world_.save();
    remember(now);
  }
  cur_ = now;
  world_.load(cur_);
  // Every hash this peer sent from the snapshot's frame on is recomputed and sent again, the
  // repaired frame first (the host forgets the stale ones when that one matches).
  for (auto it = sent_hashes_.lower_bound(snap.frame); it != sent_hashes_.end(); ++it)
    if (const MatchState* st = stateAt(*it)) {
      hashes_.recordOwn(*it, st->hash(model_));
      link_.send(net::StateHash{*it, st->hash(model_)});
    }
  hashes_.snapshotLoaded(snap.frame);
  if (!open_frame_) {
    open_frame_ = snap.frame;
    open_since_ = Clock::now();
    const std::string text = "desync at frame " + std::to_string(snap.frame) + " (reported by the host)";
    logDesync(snap.frame, text);
    ctx_.event(SessionEvent::Kind::DesyncDetected, text, snap.frame);
  }
  recordCorrection(snap.frame, "loaded the host's snapshot and replayed " + std::to_string(until - snap.frame) +
                                   " frames; differences: " + (diffs.empty() ? std::string("none") : join(diffs, "; ")));
  inputs_dirty_ = true;
  // The repaired history decides the ending too.
  if (phase_ == PeerSession::Phase::Ending && cur_.result == MatchResult::Running &&
      !(config_.stop_frame && cur_.frame >= config_.stop_frame)) {
    phase_ = PeerSession::Phase::Playing;
    end_frame_.reset();
  } else if (phase_ == PeerSession::Phase::Playing && cur_.result != MatchResult::Running) {
    beginEnding(RecordEnd::MatchOver, "the match is over");
  }
  judge();
}

void PeerMatch::onBye(const net::Bye& b) {
  if (leaving_) return;
  if (b.code != net::ByeCode::MatchOver) {
    const RecordEnd kind = b.code == net::ByeCode::ProtocolError ? RecordEnd::ProtocolError : RecordEnd::Quit;
    return finish(kind, "the opponent left: " + b.reason, false, SessionEvent::Kind::PeerLost);
  }
  // The opponent confirmed its final frame against our hash of it before it said goodbye:
  // that frame is the end for both, even if this peer already stepped past it.
  const auto last = hashes_.newestPeerFrame();
  const bool agreed = last && hashes_.own(*last) && *hashes_.own(*last) == *hashes_.peer(*last) && stateAt(*last);
  if (agreed && cur_.frame != *last) {
    cur_ = *stateAt(*last);
    prev_ = stateAt(*last - 1) ? *stateAt(*last - 1) : cur_;
  }
  const RecordEnd kind = cur_.result != MatchResult::Running ? RecordEnd::MatchOver : RecordEnd::FrameLimit;
  const std::string where = last ? " after frame " + std::to_string(*last) : "";
  finish(kind,
         agreed ? "the opponent ended the match" + where
                : "the opponent ended the match" + where + " before the final states agreed",
         agreed, SessionEvent::Kind::MatchOver);
}

void PeerMatch::beginEnding(RecordEnd kind, const std::string& reason) {
  if (phase_ != PeerSession::Phase::Playing) return;
  phase_ = PeerSession::Phase::Ending;
  end_frame_ = cur_.frame;
  end_kind_ = kind;
  ctx_.sum.reason = reason;
  ending_deadline_ = Clock::now() + std::chrono::milliseconds(config_.timeout_ms);
  status_.waiting = true;
  // Send the final hash even if this frame was hashed already: the opponent needs to know
  // this is where this peer stops.
  sendHash(cur_.frame, cur_.hash(model_));
}

// While the opponent makes progress it is worth waiting for its final hash.
void PeerMatch::keepEndingAlive() {
  if (phase_ == PeerSession::Phase::Ending && !leaving_)
    ending_deadline_ = Clock::now() + std::chrono::milliseconds(config_.timeout_ms);
}

void PeerMatch::maybeConclude() {
  if (phase_ != PeerSession::Phase::Ending || leaving_ || !end_frame_ || hashes_.openDesync()) return;
  const auto mine = hashes_.own(*end_frame_), theirs = hashes_.peer(*end_frame_);
  if (!mine || !theirs || *mine != *theirs) return;
  link_.leave(net::ByeCode::MatchOver, ctx_.sum.reason);
  finish(end_kind_, ctx_.sum.reason, true, SessionEvent::Kind::MatchOver);
}

// The match is decided: fill in the summary, save the record, and let the goodbye go out.
void PeerMatch::finish(RecordEnd kind, const std::string& reason, bool agreed, SessionEvent::Kind event_kind) {
  if (leaving_ || phase_ == PeerSession::Phase::Ended) return;
  leaving_ = true;
  // After an agreed end the opponent may still be waiting for our final hash or goodbye: on a
  // lossy path ENet's repeats can take longer than kLinger, and leaving_ early made the
  // opponent time out with the final state unconfirmed. Stay until the disconnect is
  // acknowledged (all reliable data delivered), for as long as a silent opponent is waited for.
  linger_until_ = Clock::now() + (agreed ? std::chrono::milliseconds(config_.timeout_ms) : kLinger);
  end_kind_ = kind;
  ctx_.sum.end = recordEndName(kind);
  ctx_.sum.reason = reason;
  ctx_.sum.agreed = agreed;
  endStall();
  status_.waiting = false;
  phase_ = PeerSession::Phase::Ending;
  fillSummary();
  ctx_.event(event_kind, reason, cur_.frame);
  saveRecord();
  ctx_.hub->end(endOf(cur_, model_, kind, agreed, reason.substr(0, kMaxStreamTextBytes)), ctx_.nowS());
}

void PeerMatch::fillSummary() {
  const auto now_totals = link_.totals();
  ctx_.sum.seconds = std::chrono::duration<double>(Clock::now() - started_at_).count();
  ctx_.sum.bytes_in = now_totals.bytes_in - totals_at_start_.bytes_in;
  ctx_.sum.bytes_out = now_totals.bytes_out - totals_at_start_.bytes_out;
  ctx_.sum.bytes_in_per_s = ctx_.sum.seconds > 0 ? double(ctx_.sum.bytes_in) / ctx_.sum.seconds : 0;
  ctx_.sum.bytes_out_per_s = ctx_.sum.seconds > 0 ? double(ctx_.sum.bytes_out) / ctx_.sum.seconds : 0;
  const net::RttEstimator& rtt = link_.rtt();
  ctx_.sum.rtt_samples = rtt.count();
  ctx_.sum.rtt_mean_ms = rtt.mean();
  ctx_.sum.rtt_min_ms = rtt.min();
  ctx_.sum.rtt_max_ms = rtt.max();
  ctx_.sum.rtt_last_ms = rtt.smoothed();
  ctx_.sum.input_delay_final = delay_.frames();
  ctx_.sum.input_delay_min = delay_.min();
  ctx_.sum.input_delay_max = delay_.max();
  ctx_.sum.desyncs_detected = hashes_.detected();
  ctx_.sum.desyncs_corrected = hashes_.corrected();
}

void PeerMatch::saveRecord() {
  if (record_saved_ || (config_.record_path.empty() && config_.replay_folder.empty())) return;
  record_saved_ = true;
  MatchRecord r;
  r.model_hash = model_.hash();
  r.simulation_hash = model_.simulationHash();
  r.seed = seed_;
  r.start_distance = welcome_.start_distance;
  r.local_fighter = static_cast<std::uint8_t>(me_);
  r.names = names_;
  r.input_delay = welcome_.input_delay;
  r.hash_interval = welcome_.hash_interval;
  std::vector<std::array<FighterTasks, 2>> tasks;  // both players' HUD tasks, for the replay's HUDs
  for (std::uint32_t f = 0; f < cur_.frame && f < finished_.size(); ++f) {
    r.actions.push_back(finished_[f].actions);
    auto& t = tasks.emplace_back();
    for (std::size_t i = 0; i < 2; ++i) {
      try {
        t[i] = decodeHudTasks(finished_[f].hud[i]);
      } catch (const DecodeError&) {
        t[i] = {};  // the opponent's summary did not decode: shown as guard
      }
    }
  }
  for (const net::HashEvent& ev : hashes_.history())
    r.checks.push_back({ev.frame, ev.own, ev.peer, static_cast<std::uint8_t>(ev.kind)});
  r.desyncs = desyncs_;
  r.final_frame = cur_.frame;
  r.final_hash = cur_.hash(model_);
  r.score = {cur_.fighters[0].score, cur_.fighters[1].score};
  r.result = cur_.result;
  r.end = end_kind_;
  r.agreed = ctx_.sum.agreed;
  r.reason = ctx_.sum.reason;
  const Record record = recordOfNetworkMatch(model_, r, keyframes_, tasks);  // version 2
  if (!config_.record_path.empty()) {
    try {
      kumite::saveRecord(config_.record_path, record);  // atomically
      message("match record saved to " + config_.record_path);
    } catch (const std::exception& e) {
      message(std::string("could not save the match record: ") + e.what());
    }
  }
  if (!config_.replay_folder.empty() && cur_.frame > 0) {
    try {
      const std::time_t started = std::time(nullptr) - static_cast<std::time_t>(ctx_.sum.seconds);
      message("replay kept as " + saveToReplayFolder(config_.replay_folder, record, started).string());
    } catch (const std::exception& e) {
      message(std::string("could not keep the replay: ") + e.what());
    }
  }
}

}  // namespace kumite
