// The host's invitation: the friend's commands found in the host's messages, exactly as
// they were printed, and nothing taken from other messages.

#include "client/invite.h"

#include <catch2/catch.hpp>

using namespace kumite::client;
using Commands = std::vector<std::string>;

TEST_CASE("the invitation takes the friend's commands from the host's message", "[invite]") {
  const auto mapped = inviteOf("tell your friend:  kumite join 203.0.113.7:7777   or   kumite join K7QD-3M2A-9XFT");
  REQUIRE(mapped);
  CHECK(mapped->commands == Commands{"kumite join 203.0.113.7:7777", "kumite join K7QD-3M2A-9XFT"});
  CHECK(mapped->hasCode());
  const auto stun = inviteOf(
      "no router forwards UDP 7777, so a friend elsewhere cannot join directly. Tell your friend to run:  kumite join "
      "K7QD-3M2A-9XFT --code-out  and to send you the code it prints; then run:  kumite host --peer THEIR-CODE");
  REQUIRE(stun);
  CHECK(stun->commands == Commands{"kumite join K7QD-3M2A-9XFT --code-out"});
  CHECK_FALSE(inviteOf("no public address known (no router mapping, STUN off): a friend elsewhere can join only if ..."));
  CHECK_FALSE(inviteOf("opponent lost: kumite join 1.2.3.4"));
  CHECK_FALSE(inviteOf("tell your friend: nothing"));
  auto lan = inviteOf("on the same network:  kumite join 192.168.1.20:7777");
  REQUIRE(lan);
  CHECK(lan->commands == Commands{"kumite join 192.168.1.20:7777"});
  CHECK_FALSE(lan->hasCode());
  lan->merge(*mapped);
  lan->merge(*mapped);  // said twice: listed once
  CHECK(lan->commands == Commands{"kumite join 192.168.1.20:7777", "kumite join 203.0.113.7:7777", "kumite join K7QD-3M2A-9XFT"});
}

TEST_CASE("the invitation panel has one Copy button per command, inside the window", "[invite]") {
  const auto in = inviteOf("tell your friend:  kumite join 203.0.113.7:7777   or   kumite join K7QD-3M2A-9XFT");
  REQUIRE(in);
  const auto b = inviteButtons(*in, 960, 540);
  REQUIRE(b.size() == 2);
  CHECK(b[1].command == 1);
  CHECK(b[1].y > b[0].y + b[0].h);
  for (const auto& x : b) CHECK((x.x > 0 && x.x + x.w < 960 && x.y > 0 && x.y + x.h < 540));
}
