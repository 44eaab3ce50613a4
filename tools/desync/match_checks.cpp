// The checks of a `kumite-desync match` run, each with the figure that decides it:
//  - every injected drift is detected at the next hash check and corrected;
//  - no desync happens that the script did not cause (unless it expects them: cross-build);
//  - no stall is longer than the bound (plus the duration of a fault it overlaps);
//  - after each freeze or blackout the input delay is back within one frame of its value
//    before the fault within 3 s;
//  - both peers end with the same final state (same frame and hash), exit 0;
//  - both match records verify (verify.h);
//  - a killed peer: the survivor notices within its timeout, ends with "peer lost" and keeps
//    a record that verifies.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "kumite/sim/state_diff.h"
#include "kumite/sim/state_text.h"
#include "match_run.h"
#include "verify.h"

namespace fs = std::filesystem;

namespace kumite::desync {
namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

constexpr double kDelayRecoveryS = 3.0;
constexpr double kStartUpS = 2.0, kStartUpMs = 2000;  // stalls beginning in the first 2 s may last 2 s longer
constexpr double kLingerMs = 3000;                    // a peer ending by a fault lingers 1.5 s for its goodbye; a margin on top

// The frame whose hash check finds a drift injected after frame `p`: the next on the H grid,
// or the last frame (both peers hash the frame they end on).
std::uint32_t dueCheck(std::uint32_t p, std::uint32_t h, std::uint32_t frames) { return std::min((p + h - 1) / h * h, frames); }

// The last frame played: --frames, or earlier when the match was won (or a peer ended it).
std::uint32_t lastFrame(const MatchRun& run) {
  std::uint32_t last = run.frames;
  for (const PeerEnd& e : run.ends)
    if (e.final_frame) last = std::min(last, *e.final_frame);
  return last;
}

// Injected drifts: each must be found at the next hash check and repaired.
CheckResult driftsCorrected(const MatchRun& run) {
  CheckResult c{"every injected drift is detected at the next hash check and corrected", true, ""};
  const std::uint32_t h = run.hash_interval;
  int n = 0, found = 0, fixed_n = 0;
  std::vector<double> ms;
  std::string first_problem;
  for (PeerRole r : {PeerRole::Host, PeerRole::Join})
    for (std::uint32_t p : run.script.perturbFrames(r, lastFrame(run))) {
      const std::uint32_t due = dueCheck(p, h, lastFrame(run));
      ++n;
      bool detected = false, corrected = false;
      for (const DesyncEvent& d : run.desyncs)
        if (d.frame == due) {
          detected = true;
          corrected |= d.corrected_t.has_value();
          if (d.correction_ms) ms.push_back(*d.correction_ms);
        }
      found += detected;
      fixed_n += corrected;
      if (first_problem.empty() && (!detected || !corrected))
        first_problem = std::string("the drift on the ") + roleName(r) + " after frame " + std::to_string(p) + " was " +
                        (!detected ? "not detected at frame " + std::to_string(due)
                                   : "detected at frame " + std::to_string(due) + " but never corrected");
    }
  if (n == 0) {
    c.figure = "no drift injected";
    return c;
  }
  c.passed = found == n && fixed_n == n;
  c.figure = std::to_string(n) + " injected, " + std::to_string(found) + " detected at the next check, " +
             std::to_string(fixed_n) + " corrected";
  if (!ms.empty())
    c.figure += " (correction " + fixed(percentile(ms, 50), 0) + " ms median, " + fixed(percentile(ms, 100), 0) + " ms max)";
  if (!first_problem.empty()) c.figure += "; " + first_problem;
  return c;
}

CheckResult noUnexpectedDesync(const MatchRun& run) {
  CheckResult c{"no desync the script did not cause", true, ""};
  std::vector<std::uint32_t> due;
  for (PeerRole r : {PeerRole::Host, PeerRole::Join})
    for (std::uint32_t p : run.script.perturbFrames(r, lastFrame(run)))
      due.push_back(dueCheck(p, run.hash_interval, lastFrame(run)));
  std::vector<std::uint32_t> extra;
  for (const DesyncEvent& d : run.desyncs)
    if (std::find(due.begin(), due.end(), d.frame) == due.end() && std::find(extra.begin(), extra.end(), d.frame) == extra.end())
      extra.push_back(d.frame);
  if (run.script.expect_desyncs) {
    c.name = "desyncs are expected (drifting builds): every one is corrected";
    int open = 0;
    for (const DesyncEvent& d : run.desyncs) open += !d.corrected_t;
    c.passed = open == 0;
    c.figure = std::to_string(extra.size()) + " desynced frames, " + std::to_string(open) + " reports left uncorrected";
    return c;
  }
  c.passed = extra.empty();
  c.figure =
      extra.empty() ? "none" : std::to_string(extra.size()) + " unexplained, first at frame " + std::to_string(extra.front());
  return c;
}

CheckResult stallsBounded(const MatchRun& run) {
  CheckResult c{"no stall longer than the bound", true, ""};
  struct Stall {
    double ms = 0, allowed = 0, start = 0;
    PeerRole peer = PeerRole::Host;
    std::string during;
  };
  std::vector<Stall> stalls;
  for (PeerRole r : {PeerRole::Host, PeerRole::Join}) {
    const auto& st = run.status[static_cast<std::size_t>(r)];
    for (std::size_t i = 0; i < st.size();) {
      if (!st[i].waiting) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j + 1 < st.size() && st[j + 1].waiting) ++j;
      // The stall lasted from its first waiting sample until the next sample that was not.
      Stall s;
      s.peer = r;
      s.start = i > 0 ? st[i - 1].t : st[i].t;
      double end = j + 1 < st.size() ? st[j + 1].t : st[j].t;
      // A survivor stops waiting when it notices the lost opponent (then it says goodbye and ends).
      if (const auto& lost = run.ends[static_cast<std::size_t>(r)].lost_t; lost && *lost > st[i].t) end = std::min(end, *lost);
      s.ms = (end - s.start) * 1000;
      s.allowed = run.stall_bound_ms;
      // The first frames wait while the input delay rises to what the measured path and the
      // planner need (one frame per stepped frame): a start-up allowance of its own.
      if (s.start < kStartUpS) {
        s.allowed += kStartUpMs;
        s.during = "at the start";
      }
      for (const FaultEvent& f : run.faults)
        if (f.done && f.start_t < end + 1 && f.end_t + run.stall_bound_ms / 1000 > s.start) {
          // A kill leaves the survivor waiting for its timeout (then a goodbye's linger).
          s.allowed += f.what.rfind("kill", 0) == 0 ? run.timeout_ms + kLingerMs : (f.end_t - f.start_t) * 1000;
          s.during += (s.during.empty() ? "during " : ", during ") + f.what;
        }
      stalls.push_back(s);
      i = j + 1;
    }
  }
  if (stalls.empty()) {
    c.figure = "no stall seen";
    return c;
  }
  auto text = [](const Stall& s) {
    return fixed(s.ms, 0) + " ms (" + roleName(s.peer) + " at " + fixed(s.start, 1) + " s" +
           (s.during.empty() ? "" : ", " + s.during) + "; allowed " + fixed(s.allowed, 0) + " ms)";
  };
  const auto longest = std::max_element(stalls.begin(), stalls.end(), [](const Stall& a, const Stall& b) { return a.ms < b.ms; });
  const auto outside = std::max_element(stalls.begin(), stalls.end(), [](const Stall& a, const Stall& b) {
    return (a.during.empty() ? a.ms : 0) < (b.during.empty() ? b.ms : 0);
  });
  int over = 0;
  for (const Stall& s : stalls) over += s.ms > s.allowed;
  c.passed = over == 0;
  c.figure = std::to_string(stalls.size()) + " stalls; longest " + text(*longest);
  if (outside->during.empty() && &*outside != &*longest) c.figure += "; longest outside faults " + text(*outside);
  if (over > 0) c.figure += "; " + std::to_string(over) + " over their bound";
  return c;
}

CheckResult delayRecovers(const MatchRun& run) {
  CheckResult c{"after each freeze or blackout the input delay is back within 1 frame within 3 s", true, ""};
  int faults = 0;
  std::string parts;
  for (const FaultEvent& f : run.faults) {
    if (!f.done || f.what.rfind("kill", 0) == 0) continue;
    ++faults;
    for (PeerRole r : {PeerRole::Host, PeerRole::Join}) {
      const auto& st = run.status[static_cast<std::size_t>(r)];
      // Before: the largest delay in the second before the fault began.
      std::optional<int> before;
      for (const StatusSample& s : st)
        if (s.t <= f.start_t && s.t >= f.start_t - 1.0) before = std::max(before.value_or(0), s.delay);
      if (!before) continue;
      std::optional<double> back;
      double last_t = 0;
      for (const StatusSample& s : st) {
        last_t = std::max(last_t, s.t);
        if (s.t >= f.end_t && !back && s.delay <= *before + 1) back = s.t - f.end_t;
      }
      int peak = 0;
      for (const StatusSample& s : st)
        if (s.t >= f.start_t && s.t <= f.end_t + kDelayRecoveryS) peak = std::max(peak, s.delay);
      const bool ok = back && *back <= kDelayRecoveryS;
      c.passed &= ok;
      parts += (parts.empty() ? "" : "; ") + f.what + ", " + roleName(r) + ": " + std::to_string(*before) +
               " frames before, peak " + std::to_string(peak) + ", " +
               (back ? "back after " + fixed(*back, 2) + " s"
                     : "never back (match ended " + fixed(last_t - f.end_t, 1) + " s after the fault)");
    }
  }
  c.figure = faults == 0 ? "no freeze or blackout" : parts;
  return c;
}

CheckResult finalStatesAgree(const MatchRun& run) {
  CheckResult c{"both peers end with the same final state and exit 0", false, ""};
  const PeerEnd& h = run.ends[0];
  const PeerEnd& j = run.ends[1];
  const auto code = [](const PeerEnd& e) { return e.exit_code ? std::to_string(*e.exit_code) : std::string("none"); };
  if (h.final_hash.empty() || j.final_hash.empty()) {
    c.figure = "a peer printed no final line (host exit " + code(h) + ", join exit " + code(j) + ")";
    return c;
  }
  c.passed = h.final_frame == j.final_frame && h.final_hash == j.final_hash && h.exit_code == 0 && j.exit_code == 0;
  c.figure = "host frame " + std::to_string(*h.final_frame) + " hash " + h.final_hash + ", join frame " +
             std::to_string(*j.final_frame) + " hash " + j.final_hash + "; exit codes " + code(h) + ", " + code(j);
  return c;
}

CheckResult recordsVerify(const MatchRun& run, const Model& model, const std::vector<PeerRole>& peers) {
  CheckResult c{
      peers.size() == 2 ? "both match records verify" : std::string("the ") + roleName(peers[0]) + "'s match record verifies",
      true, ""};
  for (PeerRole r : peers) {
    const PeerEnd& e = run.ends[static_cast<std::size_t>(r)];
    std::string verdict;
    try {
      const RecordVerdict v = verifyMatchRecord(loadRecord(e.record_path), model);
      c.passed &= v.passed;
      verdict = (v.passed ? "" : "FAILED: ") + v.summary;
    } catch (const std::exception& ex) {
      c.passed = false;
      verdict = std::string("unreadable: ") + ex.what();
    }
    c.figure += (c.figure.empty() ? "" : "; ") + std::string(roleName(r)) + ": " + verdict;
  }
  return c;
}

CheckResult survivorNotices(const MatchRun& run, PeerRole killed) {
  const PeerRole other = killed == PeerRole::Host ? PeerRole::Join : PeerRole::Host;
  CheckResult c{
      std::string("the ") + roleName(other) + " notices the lost " + roleName(killed) + " within its timeout and ends cleanly",
      false, ""};
  double kill_t = 0;
  for (const FaultEvent& f : run.faults)
    if (f.what == std::string("kill ") + roleName(killed)) kill_t = f.start_t;
  const PeerEnd& e = run.ends[static_cast<std::size_t>(other)];
  if (!e.exit_code || !e.ended_t) {
    c.figure = "it did not end";
    return c;
  }
  if (!e.lost_t) {
    c.figure = "it ended (exit " + std::to_string(*e.exit_code) + ") without logging that the opponent stopped answering";
    return c;
  }
  // Noticed: its timeout of silence, plus a margin for a loaded machine. Ended: the goodbye's
  // linger after that, and the record and report written.
  const double noticed = *e.lost_t - kill_t, allowed = run.timeout_ms / 1000 + 1.5;
  const double ended = *e.ended_t - *e.lost_t, allowed_end = kLingerMs / 1000 + 2.0;
  c.passed = *e.exit_code == 6 && noticed <= allowed && ended <= allowed_end;
  c.figure = "noticed " + fixed(noticed, 1) + " s after the kill (timeout " + fixed(run.timeout_ms / 1000, 1) + " s, allowed " +
             fixed(allowed, 1) + " s), exit " + std::to_string(*e.exit_code) + " (6: ended by a fault) " + fixed(ended, 1) +
             " s after that (allowed " + fixed(allowed_end, 1) + " s)";
  return c;
}

}  // namespace

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

std::vector<CheckResult> checkRun(const MatchRun& run, const Model& model) {
  std::vector<CheckResult> out;
  if (!run.started) {
    out.push_back({"the match starts", false,
                   "it never started; host: " + run.ends[0].last_stderr.substr(0, 300) +
                       " join: " + run.ends[1].last_stderr.substr(0, 300)});
    return out;
  }
  out.push_back(driftsCorrected(run));
  out.push_back(noUnexpectedDesync(run));
  out.push_back(stallsBounded(run));
  out.push_back(delayRecovers(run));
  if (run.script.kills()) {
    const PeerRole killed = run.script.kills(PeerRole::Host) ? PeerRole::Host : PeerRole::Join;
    out.push_back(survivorNotices(run, killed));
    out.push_back(recordsVerify(run, model, {killed == PeerRole::Host ? PeerRole::Join : PeerRole::Host}));
  } else {
    out.push_back(finalStatesAgree(run));
    out.push_back(recordsVerify(run, model, {PeerRole::Host, PeerRole::Join}));
  }
  return out;
}

DriftReport driftReport(const MatchRun& run, const Model& model) {
  DriftReport d;
  d.hash_checks = static_cast<int>(run.frames / run.hash_interval) + 1;  // frame 0 is checked too
  std::map<std::uint32_t, bool> frames;
  for (const DesyncEvent& e : run.desyncs) {
    if (frames.contains(e.frame)) continue;
    frames[e.frame] = true;
    // The joiner writes its own state and the host's snapshot of the desynced frame.
    const fs::path own = fs::path(run.dump_dir) / ("desync-" + std::to_string(e.frame) + "-join.txt");
    const fs::path host = fs::path(run.dump_dir) / ("desync-" + std::to_string(e.frame) + "-host-snapshot.txt");
    std::error_code ec;
    if (fs::exists(own, ec) && fs::exists(host, ec)) {
      try {
        const DriftSize s = driftSize(readStateFile(host, model), readStateFile(own, model), model);
        d.position_mm.push_back(s.position_mm);
        d.velocity_mm_s.push_back(s.velocity_mm_s);
      } catch (const std::exception&) {
        // an unreadable dump gives no figure; the check that matters is the correction
      }
    }
  }
  d.desyncs = static_cast<int>(frames.size());
  for (const DesyncEvent& e : run.desyncs)
    if (e.peer == PeerRole::Join && e.correction_ms) d.correction_ms.push_back(*e.correction_ms);
  return d;
}

}  // namespace kumite::desync
