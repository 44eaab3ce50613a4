#pragma once
// Match codes: a UDP endpoint (IPv4 address and port) written as 12 letters and digits,
// "K7QD-3M2A-9XFT", short enough to read out over a phone and type without mistakes.
//
// Layout (60 bits, most significant first, 5 bits per symbol of Crockford's base 32):
//   1 bit   side: 0 the host's code (for `kumite join CODE`), 1 a joiner's (for `kumite host --peer`)
//   1 bit   symmetric: the sender's NAT gives each destination its own port (hole punching to it
//           only works if the other side's NAT does not)
//   32 bits IPv4 address, 16 bits port
//   10 bits CRC-10 (polynomial 0x233) of the 50 bits above: catches every wrong symbol and
//           every swap of two neighbouring symbols.
// Crockford's alphabet leaves out I, L, O and U; reading accepts lower case, 'O' for 0 and
// 'I'/'L' for 1, and ignores '-' and spaces.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace kumite::net {

/// Which side a match code belongs to.
enum class CodeSide : std::uint8_t {
  Host,    ///< the host's endpoint: the joiner runs `kumite join CODE`
  Joiner,  ///< a joiner's endpoint: the host runs `kumite host --peer CODE`
};

/// What a match code says.
struct MatchCode {
  CodeSide side = CodeSide::Host;
  bool symmetric = false;  ///< the sender's NAT maps each destination to its own port
  std::uint32_t ipv4 = 0;  ///< host byte order (1.2.3.4 is 0x01020304)
  std::uint16_t port = 0;

  friend bool operator==(const MatchCode&, const MatchCode&) = default;
};

/// The code as people see it: three groups of four symbols joined by '-'.
std::string formatMatchCode(const MatchCode& code);

/// Reads a code typed by a person. Throws std::invalid_argument with a message for a person
/// ("... a symbol is wrong or two are swapped") when the text is not a valid code.
MatchCode parseMatchCode(std::string_view text);

/// True when `text` has the shape of a match code (12 symbols of the alphabet, with or without
/// the dashes, no dots or colons), valid or not: `kumite join` tells a code from an address so.
bool looksLikeMatchCode(std::string_view text);

/// "a.b.c.d" of a host-order IPv4 address.
std::string ipv4Text(std::uint32_t ipv4);
/// The host-order address of dotted-quad text, or nothing when it is not one.
std::optional<std::uint32_t> parseIpv4(std::string_view text);

}  // namespace kumite::net
