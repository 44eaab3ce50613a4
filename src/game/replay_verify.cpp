#include "game/replay_verify.h"

#include <sstream>

#include "game/stream_follower.h"
#include "kumite/sim/hash.h"

namespace kumite {
VerifyReport verifyStream(const Model& model, std::span<const StreamEntry> entries, const VerifyProgress& progress) {
  VerifyReport rep;
  if (entries.empty() || !std::holds_alternative<StreamHeader>(entries.front())) {
    rep.error = "the stream does not start with its header";
    return rep;
  }
  // A stream that starts with a snapshot of a later frame (a spectator's) starts there.
  bool late = false;
  std::uint32_t total = 0;
  for (std::size_t i = 1; i < entries.size(); ++i) {
    if (const auto* s = std::get_if<StreamSnapshot>(&entries[i]); s && total == 0 && i <= 2) late = s->frame != 0;
    if (const auto* f = std::get_if<StreamFrames>(&entries[i])) total = f->endFrame();
  }
  StreamFollower follower(model, late ? FollowFrom::Snapshot : FollowFrom::Start);
  bool started = false;
  const auto drain = [&] {
    for (const SessionEvent& e : follower.pollEvents()) {
      if (e.kind != SessionEvent::Kind::DesyncDetected) continue;
      ++rep.disagreement_count;
      rep.disagreement_frames.push_back(e.frame);
      if (rep.disagreements.size() < VerifyReport::kMaxListed) rep.disagreements.push_back({e.frame, e.text});
    }
  };
  for (const StreamEntry& e : entries) {
    if (const auto* d = std::get_if<StreamDesync>(&e))
      rep.recorded_desyncs.push_back("frame " + std::to_string(d->frame) + ": " + d->text);
    follower.push(e);
    if (!started && follower.phase() == FollowPhase::Following) {
      started = true;
      rep.first_frame = follower.current().frame;
    }
    while (follower.stepOne()) {
      ++rep.frames;
      drain();
      if (progress && rep.frames % 256 == 0) progress(follower.current().frame, total);
    }
    drain();
  }
  if (progress) progress(follower.current().frame, total);
  rep.final_state = follower.current();
  rep.end = follower.end();
  rep.hashes_checked = follower.hashesChecked();
  if (rep.end)
    rep.end_matches = rep.final_state.frame == rep.end->final_frame && rep.final_state.hash(model) == rep.end->final_hash;
  if (follower.phase() == FollowPhase::Failed)
    rep.error = follower.error();
  else if (!started)
    rep.error = "the stream holds no state to start from";
  return rep;
}

VerifyReport verifyRecord(const Model& model, const Record& record, const VerifyProgress& progress) {
  if (record.model_hash != model.hash()) {
    VerifyReport rep;
    rep.error = modelMismatch(model, record, record.model_hash);
    return rep;
  }
  return verifyStream(model, record.entries, progress);
}

std::string verifyText(const VerifyReport& r, const Model& model) {
  std::ostringstream o;
  if (!r.error.empty()) {
    o << "verify: cannot follow the record: " << r.error << "\n";
    return o.str();
  }
  o << "verify: stepped " << r.frames << " frames from frame " << r.first_frame << " to " << r.final_state.frame << "; "
    << r.hashes_checked << " hashes checked\n";
  for (const std::string& d : r.recorded_desyncs) o << "verify: the players logged a desync at " << d << "\n";
  if (r.disagreements.empty()) {
    o << "verify: every recorded hash and snapshot agrees\n";
  } else {
    o << "verify: first disagreement at frame " << r.disagreements.front().frame << ": " << r.disagreements.front().text << "\n";
    for (std::size_t i = 1; i < r.disagreements.size(); ++i)
      o << "verify: then at frame " << r.disagreements[i].frame << ": " << r.disagreements[i].text << "\n";
    if (r.disagreement_count > static_cast<int>(r.disagreements.size()))
      o << "verify: ... " << r.disagreement_count - static_cast<int>(r.disagreements.size()) << " more\n";
  }
  if (r.end)
    o << "verify: the record ends at frame " << r.end->final_frame << " hash=" << hashHex(r.end->final_hash) << " ("
      << recordEndName(r.end->end) << ", " << (r.end->agreed ? "both players agreed" : "not confirmed by both players")
      << "): " << (r.end_matches ? "reached exactly" : "NOT reached: the final state differs") << "\n";
  else
    o << "verify: the record has no end entry (the match was cut short)\n";
  o << "verify: " << (r.ok() ? "OK" : "FAILED") << " (" << hashHex(r.final_state.hash(model)) << ")\n";
  return o.str();
}

nlohmann::ordered_json verifyJson(const VerifyReport& r, const Model& model) {
  nlohmann::ordered_json disagreements = nlohmann::ordered_json::array();
  for (const auto& d : r.disagreements) disagreements.push_back({{"frame", d.frame}, {"text", d.text}});
  nlohmann::ordered_json end;  // null: the record has no end entry
  if (r.end)
    end = {{"frame", r.end->final_frame},
           {"hash", hashHex(r.end->final_hash)},
           {"kind", recordEndName(r.end->end)},
           {"agreed", r.end->agreed},
           {"reached", r.end_matches}};
  return {{"ok", r.ok()},
          {"frame", r.final_state.frame},
          {"hash", hashHex(r.final_state.hash(model))},
          {"score", {r.final_state.fighters[0].score, r.final_state.fighters[1].score}},
          {"first_frame", r.first_frame},
          {"frames", r.frames},
          {"hashes_checked", r.hashes_checked},
          {"disagreement_count", r.disagreement_count},
          {"disagreements", disagreements},
          {"recorded_desyncs", r.recorded_desyncs},
          {"end", end},
          {"error", r.error}};
}

}  // namespace kumite
