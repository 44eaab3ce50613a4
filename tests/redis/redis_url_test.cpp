// redis://HOST[:PORT]/MATCH as --publish and `kumite spectate` take it.

#include "game/redis_url.h"

#include <catch2/catch.hpp>

using namespace kumite;

namespace {

std::string refusal(const std::string& text) {
  try {
    parseRedisUrl(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("redis addresses parse into host, port and match", "[redis]") {
  const RedisTarget t = parseRedisUrl("redis://127.0.0.1:6380/final-2026.round_1");
  CHECK(t.host == "127.0.0.1");
  CHECK(t.port == 6380);
  CHECK(t.match == "final-2026.round_1");
  CHECK(t.key() == "kumite:final-2026.round_1");
  CHECK(t.url() == "redis://127.0.0.1:6380/final-2026.round_1");
  const RedisTarget d = parseRedisUrl("redis://localhost/m");
  CHECK(d.port == kDefaultRedisPort);
  CHECK(parseRedisUrl(d.url()) == d);
  CHECK(isRedisUrl("redis://x/y"));
  CHECK_FALSE(isRedisUrl("127.0.0.1:7777"));
}

TEST_CASE("malformed redis addresses are refused with the reason", "[redis]") {
  CHECK_THAT(refusal("http://127.0.0.1/m"), Catch::Contains("not a redis:// address"));
  CHECK_THAT(refusal("redis://127.0.0.1"), Catch::Contains("the match name is missing"));
  CHECK_THAT(refusal("redis://127.0.0.1/"), Catch::Contains("the match name is missing"));
  CHECK_THAT(refusal("redis:///m"), Catch::Contains("the host is missing"));
  CHECK_THAT(refusal("redis://127.0.0.1:0/m"), Catch::Contains("port must be 1 to 65535"));
  CHECK_THAT(refusal("redis://127.0.0.1:99999/m"), Catch::Contains("port must be 1 to 65535"));
  CHECK_THAT(refusal("redis://127.0.0.1:ab/m"), Catch::Contains("is not a number"));
  CHECK_THAT(refusal("redis://user:pw@127.0.0.1/m"), Catch::Contains("passwords are not supported"));
  CHECK_THAT(refusal("redis://127.0.0.1/m?db=2"), Catch::Contains("options after the match name"));
  CHECK_THAT(refusal("redis://127.0.0.1/a/b"), Catch::Contains("only letters, digits"));
  CHECK_THAT(refusal("redis://127.0.0.1/" + std::string(65, 'a')), Catch::Contains("longer than 64"));
  CHECK_THAT(refusal("redis://127.0.0.1/m"), Catch::Equals("(accepted)"));
  CHECK_THAT(refusal("redis://x"), Catch::Contains("expected redis://HOST[:PORT]/MATCH"));
}
