#include "net/match_code.h"

#include <array>
#include <cstdio>
#include <stdexcept>

namespace kumite::net {
namespace {

constexpr std::string_view kAlphabet = "0123456789ABCDEFGHJKMNPQRSTVWXYZ";
constexpr int kSymbols = 12;
constexpr int kPayloadBits = 50;
constexpr int kCrcBits = 10;
constexpr std::uint32_t kCrcPolynomial = 0x233;  // CRC-10 (ATM): x^10+x^9+x^5+x^4+x+1

// The value of one typed symbol, or -1: Crockford's reading rules.
int symbolValue(char c) {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  if (c == 'O') c = '0';
  if (c == 'I' || c == 'L') c = '1';
  const std::size_t at = kAlphabet.find(c);
  return at == std::string_view::npos ? -1 : static_cast<int>(at);
}

std::uint32_t crc10(std::uint64_t payload) {
  std::uint32_t crc = 0;
  for (int bit = kPayloadBits - 1; bit >= 0; --bit) {
    const std::uint32_t in = static_cast<std::uint32_t>((payload >> bit) & 1u);
    const std::uint32_t top = (crc >> (kCrcBits - 1)) & 1u;
    crc = (crc << 1) & ((1u << kCrcBits) - 1);
    if (top ^ in) crc ^= kCrcPolynomial & ((1u << kCrcBits) - 1);
  }
  return crc;
}

std::uint64_t payloadOf(const MatchCode& c) {
  return (static_cast<std::uint64_t>(c.side == CodeSide::Joiner) << 49) | (static_cast<std::uint64_t>(c.symmetric) << 48) |
         (static_cast<std::uint64_t>(c.ipv4) << 16) | c.port;
}

// The symbols of `text` without dashes and spaces; false if anything else is in it.
bool symbolsOf(std::string_view text, std::array<int, kSymbols>& out, int& count) {
  count = 0;
  for (char c : text) {
    if (c == '-' || c == ' ') continue;
    const int v = symbolValue(c);
    if (v < 0) return false;
    if (count < kSymbols) out[static_cast<std::size_t>(count)] = v;
    ++count;
  }
  return true;
}

}  // namespace

std::string formatMatchCode(const MatchCode& code) {
  const std::uint64_t bits = (payloadOf(code) << kCrcBits) | crc10(payloadOf(code));
  std::string out;
  for (int i = 0; i < kSymbols; ++i) {
    if (i > 0 && i % 4 == 0) out += '-';
    out += kAlphabet[(bits >> (5 * (kSymbols - 1 - i))) & 31u];
  }
  return out;
}

bool looksLikeMatchCode(std::string_view text) {
  std::array<int, kSymbols> s{};
  int count = 0;
  return symbolsOf(text, s, count) && count == kSymbols;
}

MatchCode parseMatchCode(std::string_view text) {
  const auto fail = [&](const std::string& problem) {
    throw std::invalid_argument("'" + std::string(text) + "' is not a match code: " + problem);
  };
  std::array<int, kSymbols> s{};
  int count = 0;
  if (!symbolsOf(text, s, count)) fail("a match code has only letters and digits (like K7QD-3M2A-9XFT)");
  if (count != kSymbols) fail("a match code has 12 letters and digits, this has " + std::to_string(count));
  std::uint64_t bits = 0;
  for (int v : s) bits = (bits << 5) | static_cast<std::uint64_t>(v);
  const std::uint64_t payload = bits >> kCrcBits;
  if (crc10(payload) != (bits & ((1u << kCrcBits) - 1)))
    fail("its check does not match: a letter or digit is wrong, or two are swapped (ask for it again)");
  MatchCode c;
  c.side = (payload >> 49) & 1u ? CodeSide::Joiner : CodeSide::Host;
  c.symmetric = (payload >> 48) & 1u;
  c.ipv4 = static_cast<std::uint32_t>((payload >> 16) & 0xffffffffu);
  c.port = static_cast<std::uint16_t>(payload & 0xffffu);
  if (c.port == 0) fail("it names port 0");
  return c;
}

std::string ipv4Text(std::uint32_t ipv4) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%u.%u.%u.%u", (ipv4 >> 24) & 255u, (ipv4 >> 16) & 255u, (ipv4 >> 8) & 255u, ipv4 & 255u);
  return buf;
}

std::optional<std::uint32_t> parseIpv4(std::string_view text) {
  std::uint32_t out = 0;
  int parts = 0;
  std::size_t i = 0;
  while (parts < 4) {
    if (i >= text.size() || text[i] < '0' || text[i] > '9') return std::nullopt;
    std::uint32_t v = 0;
    int digits = 0;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
      v = v * 10 + static_cast<std::uint32_t>(text[i++] - '0');
      if (++digits > 3 || v > 255) return std::nullopt;
    }
    out = (out << 8) | v;
    if (++parts < 4) {
      if (i >= text.size() || text[i] != '.') return std::nullopt;
      ++i;
    }
  }
  if (i != text.size()) return std::nullopt;
  return out;
}

}  // namespace kumite::net
