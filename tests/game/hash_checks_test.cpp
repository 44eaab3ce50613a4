// Hash comparisons and the desync state machine of host and joiner, including the stale
// hashes a joiner sent before it was corrected.

#include "game/hash_checks.h"

#include <catch2/catch.hpp>

using namespace kumite::net;
using Kind = HashEvent::Kind;

namespace {

int count(const std::vector<HashEvent>& evs, Kind k) {
  int n = 0;
  for (const auto& e : evs) n += e.kind == k;
  return n;
}

}  // namespace

TEST_CASE("equal hashes match, whichever side hashed first", "[hash]") {
  HashChecks h(true);
  h.recordPeer(30, 7);
  CHECK(h.judge().empty());  // our own is not there yet
  h.recordOwn(30, 7);
  const auto evs = h.judge();
  REQUIRE(evs.size() == 1);
  CHECK(evs[0].kind == Kind::Match);
  CHECK(h.lastMatch() == 30u);
  CHECK(h.judge().empty());  // judged once
  CHECK(h.detected() == 0);
}

TEST_CASE("the host counts a desync once and confirms the repair by the joiner's resent hash", "[hash]") {
  HashChecks host(true);
  host.recordOwn(30, 1);
  host.recordPeer(30, 2);
  auto evs = host.judge();
  REQUIRE(evs.size() == 1);
  CHECK(evs[0].kind == Kind::Mismatch);
  CHECK(evs[0].new_desync);
  CHECK(host.openDesync() == 30u);
  // The joiner's hash of frame 60 left before it was repaired: not a second desync.
  host.recordOwn(60, 5);
  host.recordPeer(60, 6);
  evs = host.judge();
  REQUIRE(evs.size() == 1);
  CHECK_FALSE(evs[0].new_desync);
  CHECK(host.detected() == 1);
  // The repaired frame comes first, then the repaired later ones.
  host.recordPeer(30, 1);
  evs = host.judge();
  CHECK(count(evs, Kind::Corrected) == 1);
  CHECK(host.corrected() == 1);
  CHECK_FALSE(host.openDesync());
  CHECK_FALSE(host.peer(60));  // the stale one is forgotten
  host.recordPeer(60, 5);
  evs = host.judge();
  REQUIRE(evs.size() == 1);
  CHECK(evs[0].kind == Kind::Match);
  CHECK(host.detected() == 1);
}

TEST_CASE("the joiner waits for the snapshot and judges its replayed hashes anew", "[hash]") {
  HashChecks joiner(false);
  joiner.recordOwn(30, 9);
  joiner.recordPeer(30, 1);
  auto evs = joiner.judge();
  REQUIRE(evs.size() == 1);
  CHECK(evs[0].new_desync);
  joiner.recordOwn(60, 9);
  joiner.recordPeer(60, 2);
  CHECK_FALSE(joiner.judge().at(0).new_desync);  // still the same desync
  // The host's state of frame 30 was loaded; the replay gives the host's hashes.
  joiner.recordOwn(30, 1);
  joiner.recordOwn(60, 2);
  const HashEvent fixed = joiner.snapshotLoaded(30);
  CHECK(fixed.kind == Kind::Corrected);
  evs = joiner.judge();
  CHECK(count(evs, Kind::Match) == 2);
  CHECK(count(evs, Kind::Mismatch) == 0);
  CHECK(joiner.detected() == 1);
  CHECK(joiner.corrected() == 1);
}

TEST_CASE("a snapshot the joiner did not expect still counts one desync", "[hash]") {
  HashChecks joiner(false);
  joiner.recordOwn(30, 1);
  joiner.snapshotLoaded(30);
  CHECK(joiner.detected() == 1);
  CHECK(joiner.corrected() == 1);
}

TEST_CASE("the newest frame the opponent hashed is known (its end)", "[hash]") {
  HashChecks h(true);
  CHECK_FALSE(h.newestPeerFrame());
  h.recordPeer(30, 1);
  h.recordPeer(47, 2);
  CHECK(h.newestPeerFrame() == 47u);
}
