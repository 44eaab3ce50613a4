#include "kumite/sim/bytes.h"

#include <cmath>

#include "kumite/sim/hash.h"

namespace kumite {

void ByteWriter::str(const std::string& s) {
  const auto n = static_cast<std::uint16_t>(std::min<std::size_t>(s.size(), 0xffff));
  u16(n);
  out_.insert(out_.end(), s.begin(), s.begin() + n);
}

void ByteReader::need(std::size_t n) const {
  if (remaining() < n)
    fail("truncated at byte " + std::to_string(pos_) + " (needs " + std::to_string(n) + " more, has " +
         std::to_string(remaining()) + ")");
}

double ByteReader::f64() {
  const double v = std::bit_cast<double>(u64());
  if (!std::isfinite(v)) fail("non-finite number at byte " + std::to_string(pos_ - 8));
  return v;
}

std::string ByteReader::str(std::size_t max_len) {
  const std::size_t n = u16();
  if (n > max_len) fail("string of " + std::to_string(n) + " bytes exceeds the limit of " + std::to_string(max_len));
  const auto r = raw(n);
  return std::string(r.begin(), r.end());
}

std::span<const std::uint8_t> ByteReader::raw(std::size_t n) {
  need(n);
  auto r = b_.subspan(pos_, n);
  pos_ += n;
  return r;
}

void ByteReader::expectEnd() const {
  if (remaining() != 0) fail(std::to_string(remaining()) + " unexpected trailing bytes");
}

void ByteReader::fail(const std::string& problem) const { throw DecodeError(what_ + ": " + problem); }

std::string hashHex(std::uint64_t h) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i) {
    s[static_cast<std::size_t>(i)] = kDigits[h & 0xf];
    h >>= 4;
  }
  return s;
}

}  // namespace kumite
