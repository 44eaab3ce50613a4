#include "net/match_code.h"

#include <catch2/catch.hpp>
#include <stdexcept>

using namespace kumite::net;

TEST_CASE("match code: round trip of sides, flags, addresses and ports", "[nat]") {
  for (const std::uint32_t ip : {0x0B4D0102u, 0xFFFFFFFFu, 0x01020304u, 0xC0A80105u})
    for (const std::uint16_t port : {std::uint16_t{1}, std::uint16_t{7777}, std::uint16_t{65535}})
      for (const CodeSide side : {CodeSide::Host, CodeSide::Joiner})
        for (const bool symmetric : {false, true}) {
          const MatchCode c{side, symmetric, ip, port};
          const std::string text = formatMatchCode(c);
          REQUIRE(text.size() == 14);
          CHECK(text[4] == '-');
          CHECK(text[9] == '-');
          CHECK(parseMatchCode(text) == c);
          CHECK(looksLikeMatchCode(text));
        }
}

TEST_CASE("match code: read as people type it", "[nat]") {
  const MatchCode c{CodeSide::Host, false, 0x0B4D0102u, 7777};
  std::string text = formatMatchCode(c);
  std::string lower, plain;
  for (char ch : text) {
    lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (ch != '-') plain += ch;
  }
  CHECK(parseMatchCode(lower) == c);
  CHECK(parseMatchCode(plain) == c);
  CHECK(parseMatchCode(" " + text.substr(0, 4) + " " + text.substr(5)) == c);
  // Crockford's look-alikes: O is 0, I and L are 1.
  std::string confusable = text;
  for (char& ch : confusable) {
    if (ch == '0') ch = 'O';
    if (ch == '1') ch = 'l';
  }
  CHECK(parseMatchCode(confusable) == c);
}

TEST_CASE("match code: every wrong symbol and every swap of neighbours is caught", "[nat]") {
  const std::string alphabet = "0123456789ABCDEFGHJKMNPQRSTVWXYZ";
  const std::string text = formatMatchCode({CodeSide::Joiner, true, 0x5DB8D822u, 40123});
  int checked = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '-') continue;
    for (char wrong : alphabet) {
      if (wrong == text[i]) continue;
      std::string t = text;
      t[i] = wrong;
      CHECK_THROWS_AS(parseMatchCode(t), std::invalid_argument);
      ++checked;
    }
    const std::size_t next = text[i + 1 < text.size() ? i + 1 : i] == '-' ? i + 2 : i + 1;
    if (next < text.size() && text[next] != text[i]) {
      std::string t = text;
      std::swap(t[i], t[next]);
      CHECK_THROWS_AS(parseMatchCode(t), std::invalid_argument);
      ++checked;
    }
  }
  CHECK(checked > 12 * 31);
}

TEST_CASE("match code: messages for text that is no code", "[nat]") {
  CHECK_THROWS_WITH(parseMatchCode("K7QD-3M2A"), Catch::Contains("12 letters and digits, this has 8"));
  CHECK_THROWS_WITH(parseMatchCode("K7QD-3M2A-9XF!"), Catch::Contains("only letters and digits"));
  CHECK_THROWS_WITH(parseMatchCode("U7QD-3M2A-9XFT"), Catch::Contains("only letters and digits"));  // U is not in the alphabet
  CHECK_FALSE(looksLikeMatchCode("192.168.1.5"));
  CHECK_FALSE(looksLikeMatchCode("example.org:7777"));
  CHECK_FALSE(looksLikeMatchCode("localhost"));
  CHECK(looksLikeMatchCode("K7QD-3M2A-9XFT"));  // the shape; the check is parseMatchCode's job
}

TEST_CASE("match code: dotted-quad IPv4 text", "[nat]") {
  CHECK(parseIpv4("11.77.1.2") == 0x0B4D0102u);
  CHECK(ipv4Text(0x0B4D0102u) == "11.77.1.2");
  CHECK(parseIpv4("255.255.255.255") == 0xFFFFFFFFu);
  CHECK_FALSE(parseIpv4("256.1.1.1"));
  CHECK_FALSE(parseIpv4("1.2.3"));
  CHECK_FALSE(parseIpv4("1.2.3.4.5"));
  CHECK_FALSE(parseIpv4("1.2.3.4 "));
  CHECK_FALSE(parseIpv4("host.example"));
}
