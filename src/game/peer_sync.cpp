// PeerSession's hash checks, desync repair and ending (DESIGN.md, "Lockstep over ENet"): every
// H frames both peers exchange the hash of a confirmed frame; on a mismatch the host sends its
// snapshot and the joiner loads it and replays the confirmed actions since. The match ends on
// a frame both peers hashed alike: whoever stops first sends its final hash, the other answers
// with its own of that frame, and the goodbye follows only once they agree.

#include <algorithm>
#include <cmath>

#include "game/peer_session_impl.h"
#include "kumite/sim/hash.h"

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
void PeerSession::Impl::hashFrame(const MatchState& s) {
  const bool periodic = s.frame % hashInterval() == 0;
  const bool asked = hash_requests.erase(s.frame) > 0;
  if (!periodic && !asked && !(end_frame && *end_frame == s.frame)) return;
  sendHash(s.frame, s.hash(model));
}

void PeerSession::Impl::sendHash(std::uint32_t frame, std::uint64_t h) {
  hashes->recordOwn(frame, h);
  sent_hashes.insert(frame);
  link->send(net::StateHash{frame, h});
  judge();
}

void PeerSession::Impl::judge() {
  for (const net::HashEvent& ev : hashes->judge()) {
    if (ev.kind == net::HashEvent::Kind::Mismatch && ev.new_desync) onDesync(ev);
    if (ev.kind == net::HashEvent::Kind::Corrected && config.host) onHostCorrected(ev);
  }
  maybeConclude();
}

void PeerSession::Impl::onDesync(const net::HashEvent& ev) {
  open_frame = ev.frame;
  open_since = Clock::now();
  std::string text = "desync at frame " + std::to_string(ev.frame) + " (seen at frame " + std::to_string(cur.frame) +
                     "): hash here " + hex(ev.own) + ", opponent's " + hex(ev.peer);
  if (config.host) text += "; sending the host's snapshot";
  else text += "; waiting for the host's snapshot";
  logDesync(ev.frame, text);
  event(SessionEvent::Kind::DesyncDetected, text, ev.frame);
  if (config.host) sendSnapshot(ev.frame);
}

void PeerSession::Impl::logDesync(std::uint32_t frame, const std::string& text) {
  desyncs.push_back({frame, text});
  sum.desync_log.push_back(text);
}

void PeerSession::Impl::sendSnapshot(std::uint32_t frame) {
  const MatchState* s = stateAt(frame);
  if (!s) {
    message("cannot correct the desync: the state of frame " + std::to_string(frame) + " is no longer kept");
    return;
  }
  net::Snapshot snap;
  snap.frame = frame;
  snap.state = s->toBytes(model);
  if (link->send(snap)) ++sum.snapshots_sent;
}

void PeerSession::Impl::recordCorrection(std::uint32_t frame, const std::string& how) {
  const double ms = open_frame ? msSince(open_since) : 0.0;
  const double frames = double(cur.frame) - double(open_frame.value_or(frame));
  correction_ms_sum += ms;
  correction_frames_sum += frames;
  sum.correction_ms_max = std::max(sum.correction_ms_max, ms);
  const int n = hashes->corrected();
  sum.correction_ms_mean = correction_ms_sum / n;
  sum.correction_frames_mean = correction_frames_sum / n;
  const std::string text = "desync of frame " + std::to_string(open_frame.value_or(frame)) + " corrected at frame " +
                           std::to_string(cur.frame) + " (" + std::to_string(static_cast<int>(std::lround(ms))) + " ms): " + how;
  logDesync(frame, text);
  event(SessionEvent::Kind::DesyncCorrected, text, frame);
  open_frame.reset();
}

void PeerSession::Impl::onHostCorrected(const net::HashEvent& ev) {
  recordCorrection(ev.frame, "the joiner's hash of frame " + std::to_string(ev.frame) + " matches again");
}

void PeerSession::Impl::onStateHash(const net::StateHash& h) {
  keepEndingAlive();
  hashes->recordPeer(h.frame, h.hash);
  // A frame off the H grid is the opponent's end: answer it, now or once we get there.
  if (h.frame % hashInterval() != 0 && !sent_hashes.count(h.frame)) {
    if (h.frame <= cur.frame) {
      if (const MatchState* s = stateAt(h.frame)) sendHash(h.frame, s->hash(model));
    } else {
      hash_requests.insert(h.frame);
    }
  }
  judge();
}

void PeerSession::Impl::onSnapshot(const net::Snapshot& snap) {
  if (config.host) return message("ignored a snapshot from the joiner (only the host's state is canonical)");
  MatchState s;
  try {
    s = MatchState::fromBytes(snap.state, model);
  } catch (const DecodeError& e) {
    return protocolError(std::string("the host's snapshot could not be decoded: ") + e.what());
  }
  if (s.frame != snap.frame) return protocolError("the host's snapshot of frame " + std::to_string(snap.frame) + " holds frame " + std::to_string(s.frame));
  const MatchState* mine = stateAt(snap.frame);
  if (!mine || snap.frame > cur.frame)
    return message("ignored the host's snapshot of frame " + std::to_string(snap.frame) + ": this peer is at frame " +
                   std::to_string(cur.frame));
  ++sum.snapshots_received;
  const std::vector<std::string> diffs = describeDifferences(*mine, s);
  // Replay the confirmed actions since the snapshot's frame on the host's state.
  const std::uint32_t until = cur.frame;
  world.load(s);
  prev = s;
  MatchState now = s;
  remember(now);
  for (std::uint32_t f = snap.frame; f < until; ++f) {
    const Action& a0 = me == 0 ? own->at(f) : opp->at(f);
    const Action& a1 = me == 0 ? opp->at(f) : own->at(f);
    if (!world.step(a0, a1).stepped) break;
    prev = now;
    now = world.save();
    remember(now);
  }
  cur = now;
  world.load(cur);
  // Every hash this peer sent from the snapshot's frame on is recomputed and sent again, the
  // repaired frame first (the host forgets the stale ones when that one matches).
  for (auto it = sent_hashes.lower_bound(snap.frame); it != sent_hashes.end(); ++it)
    if (const MatchState* st = stateAt(*it)) {
      hashes->recordOwn(*it, st->hash(model));
      link->send(net::StateHash{*it, st->hash(model)});
    }
  hashes->snapshotLoaded(snap.frame);
  if (!open_frame) {
    open_frame = snap.frame;
    open_since = Clock::now();
    const std::string text = "desync at frame " + std::to_string(snap.frame) + " (reported by the host)";
    logDesync(snap.frame, text);
    event(SessionEvent::Kind::DesyncDetected, text, snap.frame);
  }
  recordCorrection(snap.frame, "loaded the host's snapshot and replayed " + std::to_string(until - snap.frame) +
                                   " frames; differences: " + (diffs.empty() ? std::string("none") : join(diffs, "; ")));
  inputs_dirty = true;
  // The repaired history decides the ending too.
  if (phase == Phase::Ending && cur.result == MatchResult::Running && !(config.stop_frame && cur.frame >= config.stop_frame)) {
    phase = Phase::Playing;
    end_frame.reset();
  } else if (phase == Phase::Playing && cur.result != MatchResult::Running) {
    beginEnding(RecordEnd::MatchOver, "the match is over");
  }
  judge();
}

void PeerSession::Impl::onBye(const net::Bye& b) {
  if (leaving) return;
  if (b.code != net::ByeCode::MatchOver) {
    const RecordEnd kind = b.code == net::ByeCode::ProtocolError ? RecordEnd::ProtocolError : RecordEnd::Quit;
    return finish(kind, "the opponent left: " + b.reason, false, SessionEvent::Kind::PeerLost);
  }
  // The opponent confirmed its final frame against our hash of it before it said goodbye:
  // that frame is the end for both, even if this peer already stepped past it.
  const auto last = hashes->newestPeerFrame();
  const bool agreed = last && hashes->own(*last) && *hashes->own(*last) == *hashes->peer(*last) && stateAt(*last);
  if (agreed && cur.frame != *last) {
    cur = *stateAt(*last);
    prev = stateAt(*last - 1) ? *stateAt(*last - 1) : cur;
  }
  const RecordEnd kind = cur.result != MatchResult::Running ? RecordEnd::MatchOver : RecordEnd::FrameLimit;
  const std::string where = last ? " after frame " + std::to_string(*last) : "";
  finish(kind, agreed ? "the opponent ended the match" + where : "the opponent ended the match" + where + " before the final states agreed",
         agreed, SessionEvent::Kind::MatchOver);
}

void PeerSession::Impl::beginEnding(RecordEnd kind, const std::string& reason) {
  if (phase != Phase::Playing) return;
  phase = Phase::Ending;
  end_frame = cur.frame;
  end_kind = kind;
  sum.reason = reason;
  ending_deadline = Clock::now() + std::chrono::milliseconds(config.timeout_ms);
  status.waiting = true;
  // Send the final hash even if this frame was hashed already: the opponent needs to know
  // this is where this peer stops.
  sendHash(cur.frame, cur.hash(model));
}

// While the opponent makes progress it is worth waiting for its final hash.
void PeerSession::Impl::keepEndingAlive() {
  if (phase == Phase::Ending && !leaving) ending_deadline = Clock::now() + std::chrono::milliseconds(config.timeout_ms);
}

void PeerSession::Impl::maybeConclude() {
  if (phase != Phase::Ending || leaving || !end_frame || hashes->openDesync()) return;
  const auto mine = hashes->own(*end_frame), theirs = hashes->peer(*end_frame);
  if (!mine || !theirs || *mine != *theirs) return;
  link->leave(net::ByeCode::MatchOver, sum.reason);
  finish(end_kind, sum.reason, true, SessionEvent::Kind::MatchOver);
}

// The match is decided: fill in the summary, save the record, and let the goodbye go out.
void PeerSession::Impl::finish(RecordEnd kind, const std::string& reason, bool agreed, SessionEvent::Kind event_kind) {
  if (leaving || phase == Phase::Ended) return;
  leaving = true;
  // After an agreed end the opponent may still be waiting for our final hash or goodbye: on a
  // lossy path ENet's repeats can take longer than kLinger, and leaving early made the
  // opponent time out with the final state unconfirmed. Stay until the disconnect is
  // acknowledged (all reliable data delivered), for as long as a silent opponent is waited for.
  linger_until = Clock::now() + (agreed ? std::chrono::milliseconds(config.timeout_ms) : kLinger);
  end_kind = kind;
  sum.end = recordEndName(kind);
  sum.reason = reason;
  sum.agreed = agreed;
  endStall();
  status.waiting = false;
  if (phase == Phase::Connecting) {
    phase = Phase::Ended;
    return;
  }
  phase = Phase::Ending;
  fillSummary();
  event(event_kind, reason, cur.frame);
  saveRecord();
}

void PeerSession::Impl::fillSummary() {
  const auto now_totals = link->totals();
  sum.seconds = std::chrono::duration<double>(Clock::now() - started_at).count();
  sum.bytes_in = now_totals.bytes_in - totals_at_start.bytes_in;
  sum.bytes_out = now_totals.bytes_out - totals_at_start.bytes_out;
  sum.bytes_in_per_s = sum.seconds > 0 ? double(sum.bytes_in) / sum.seconds : 0;
  sum.bytes_out_per_s = sum.seconds > 0 ? double(sum.bytes_out) / sum.seconds : 0;
  const net::RttEstimator& rtt = link->rtt();
  sum.rtt_samples = rtt.count();
  sum.rtt_mean_ms = rtt.mean();
  sum.rtt_min_ms = rtt.min();
  sum.rtt_max_ms = rtt.max();
  sum.rtt_last_ms = rtt.smoothed();
  if (delay) {
    sum.input_delay_final = delay->frames();
    sum.input_delay_min = delay->min();
    sum.input_delay_max = delay->max();
  }
  if (hashes) {
    sum.desyncs_detected = hashes->detected();
    sum.desyncs_corrected = hashes->corrected();
  }
}

void PeerSession::Impl::saveRecord() {
  if (record_saved || config.record_path.empty() || !own) return;
  record_saved = true;
  MatchRecord r;
  r.model_hash = model.hash();
  r.simulation_hash = model.simulationHash();
  r.seed = seed;
  r.start_distance = welcome.start_distance;
  r.local_fighter = static_cast<std::uint8_t>(me);
  r.names = names;
  r.input_delay = welcome.input_delay;
  r.hash_interval = welcome.hash_interval;
  for (std::uint32_t f = 0; f < cur.frame && own->has(f) && opp->has(f); ++f)
    r.actions.push_back(me == 0 ? std::array<Action, 2>{own->at(f), opp->at(f)} : std::array<Action, 2>{opp->at(f), own->at(f)});
  for (const net::HashEvent& ev : hashes->history())
    r.checks.push_back({ev.frame, ev.own, ev.peer, static_cast<std::uint8_t>(ev.kind)});
  r.desyncs = desyncs;
  r.final_frame = cur.frame;
  r.final_hash = cur.hash(model);
  r.score = {cur.fighters[0].score, cur.fighters[1].score};
  r.result = cur.result;
  r.end = end_kind;
  r.agreed = sum.agreed;
  r.reason = sum.reason;
  try {
    kumite::saveRecord(config.record_path, recordOfNetworkMatch(model, r, keyframes));  // the version-2 file, written atomically
    message("match record saved to " + config.record_path);
  } catch (const std::exception& e) {
    message(std::string("could not save the match record: ") + e.what());
  }
}

}  // namespace kumite
