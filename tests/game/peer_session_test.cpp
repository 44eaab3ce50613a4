// The planning thread's prediction and two peer sessions in one process over 127.0.0.1
// (port 0, so parallel tests never collide). The real-process tests are peer_test.sh.

#include "kumite/game/peer_session.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

#include "../support.h"
#include "game/peer_planner.h"
#include "kumite/sim/scenario.h"

using namespace kumite;

TEST_CASE("the predicted state is the confirmed one stepped with own and guessed actions", "[peer]") {
  const Model& m = test::builtinModel();
  const MatchState start = initialState(m);
  std::vector<Action> own;
  for (std::uint32_t f = 0; f < 6; ++f) own.push_back(scenarioAction(m, Scenario::Sparring, 3, 1, f));
  net::ActionStream opp(net::Prefill{2, start.fighters[0].action});
  net::FrameAction fa;
  fa.frame = 2;
  fa.action = scenarioAction(m, Scenario::Random, 3, 0, 2);
  fa.predicted = {scenarioAction(m, Scenario::Random, 3, 0, 3)};
  opp.add(fa);
  World w(m), manual(m);
  const MatchState predicted = net::predictState(w, start, 5, 1, own, opp.view(0));
  manual.load(start);
  const std::array<Action, 5> theirs{start.fighters[0].action, start.fighters[0].action, fa.action, fa.predicted[0],
                                     fa.predicted[0]};
  for (std::uint32_t f = 0; f < 5; ++f) manual.step(theirs[f], own[f]);
  CHECK(predicted == manual.save());
  CHECK(predicted.frame == 5);
  CHECK(net::predictState(w, start, 0, 1, own, opp.view(0)) == start);
}

namespace {

struct Pair {
  PeerSession host, join;
  Pair(const Model& m, const PeerSessionConfig& h, PeerSessionConfig j)
      : host(m, h), join(m, withPort(std::move(j), host.listeningPort())) {}
  static PeerSessionConfig withPort(PeerSessionConfig c, std::uint16_t port) {
    c.join_port = port;
    return c;
  }
  // Pumps both in real time until both are finished; false on the deadline.
  bool run(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    auto last = std::chrono::steady_clock::now();
    while (!(host.finished() && join.finished())) {
      if (std::chrono::steady_clock::now() > end) return false;
      const auto now = std::chrono::steady_clock::now();
      const double dt = std::chrono::duration<double>(now - last).count();
      last = now;
      host.update(dt);
      join.update(dt);
      host.pollEvents();
      join.pollEvents();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
  }
};

PeerSessionConfig bot(bool host, std::uint32_t frames) {
  PeerSessionConfig c;
  c.host = host;
  c.bind_address = "127.0.0.1";
  c.port = 0;
  c.join_address = "127.0.0.1";
  c.name = host ? "H" : "J";
  c.ai_level = 1;
  c.generations = 1;
  c.threads = 1;
  c.stop_frame = frames;
  c.timeout_ms = 3000;
  return c;
}

}  // namespace

TEST_CASE("two peers in one process play in lockstep and agree on the end", "[peer]") {
  const Model& m = test::builtinModel();
  Pair p(m, bot(true, 45), bot(false, 45));
  REQUIRE(p.run(40));
  const PeerSummary h = p.host.summary(), j = p.join.summary();
  CHECK(h.agreed);
  CHECK(j.agreed);
  CHECK(h.end == "frame_limit");
  CHECK(p.host.current().frame == 45);
  CHECK(p.host.current() == p.join.current());
  CHECK(h.desyncs_detected == 0);
  CHECK(j.snapshots_received == 0);
  CHECK(j.opponent_name == "H");
  CHECK(h.bytes_out > 0);
}

TEST_CASE("a perturbed joiner is detected at the next hash check and repaired by the host's snapshot", "[peer]") {
  const Model& m = test::builtinModel();
  PeerSessionConfig h = bot(true, 40), j = bot(false, 40);
  h.hash_interval = 10;
  j.perturb_frame = 12;
  Pair p(m, h, j);
  REQUIRE(p.run(40));
  const PeerSummary hs = p.host.summary(), js = p.join.summary();
  CHECK(hs.desyncs_detected == 1);
  CHECK(hs.desyncs_corrected == 1);
  CHECK(js.desyncs_detected == 1);
  CHECK(js.desyncs_corrected == 1);
  CHECK(hs.snapshots_sent == 1);
  CHECK(js.snapshots_received == 1);
  CHECK(p.host.current() == p.join.current());
  REQUIRE_FALSE(js.desync_log.empty());
  CHECK_THAT(js.desync_log.back(), Catch::Contains("angular velocity"));  // the differing fields, by name (state_diff.h)
}
