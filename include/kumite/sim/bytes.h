#pragma once
// Little-endian byte writer and bounds-checked reader: the one place that knows the
// byte order of everything Kumite stores or sends.

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "kumite/sim/errors.h"

namespace kumite {

/// Appends values to a byte vector in little-endian order.
class ByteWriter {
 public:
  /// Appends one unsigned integer of N bytes.
  template <typename T>
  void uint(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i)
      out_.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i)));
  }
  /// Appends a uint8.
  void u8(std::uint8_t v) { uint(v); }
  /// Appends a uint16.
  void u16(std::uint16_t v) { uint(v); }
  /// Appends a uint32.
  void u32(std::uint32_t v) { uint(v); }
  /// Appends a uint64.
  void u64(std::uint64_t v) { uint(v); }
  /// Appends an int16 (two's complement).
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  /// Appends an int32 (two's complement).
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  /// Appends an IEEE-754 double bit for bit.
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  /// Appends raw bytes.
  void raw(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  /// Appends a length-prefixed (uint16) string.
  void str(const std::string& s);
  /// The bytes written so far.
  const std::vector<std::uint8_t>& bytes() const { return out_; }
  /// Moves the bytes out.
  std::vector<std::uint8_t> take() { return std::move(out_); }

 private:
  std::vector<std::uint8_t> out_;
};

/// Reads little-endian values from a byte span; every read is bounds-checked and throws
/// DecodeError naming `what` (the thing being decoded) when the bytes run out.
class ByteReader {
 public:
  /// Reads from `bytes`; `what` names the thing decoded, for error messages.
  ByteReader(std::span<const std::uint8_t> bytes, std::string what) : b_(bytes), what_(std::move(what)) {}
  /// Reads one unsigned integer of sizeof(T) bytes.
  template <typename T>
  T uint() {
    need(sizeof(T));
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(b_[pos_ + i]) << (8 * i);
    pos_ += sizeof(T);
    return static_cast<T>(v);
  }
  /// Reads a uint8.
  std::uint8_t u8() { return uint<std::uint8_t>(); }
  /// Reads a uint16.
  std::uint16_t u16() { return uint<std::uint16_t>(); }
  /// Reads a uint32.
  std::uint32_t u32() { return uint<std::uint32_t>(); }
  /// Reads a uint64.
  std::uint64_t u64() { return uint<std::uint64_t>(); }
  /// Reads an int16.
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  /// Reads an int32.
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  /// Reads a double; refuses NaN and infinities (no valid value holds them).
  double f64();
  /// Reads a length-prefixed string of at most `max_len` bytes.
  std::string str(std::size_t max_len);
  /// Reads `n` raw bytes.
  std::span<const std::uint8_t> raw(std::size_t n);
  /// Bytes not read yet.
  std::size_t remaining() const { return b_.size() - pos_; }
  /// Throws unless every byte was read.
  void expectEnd() const;
  /// Throws DecodeError "<what>: <problem>".
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  void need(std::size_t n) const;
  std::span<const std::uint8_t> b_;
  std::size_t pos_ = 0;
  std::string what_;
};

}  // namespace kumite
