#include "game/stream_payload.h"

#include <string>
#include <zlib.h>

#include "kumite/sim/errors.h"

namespace kumite {

StreamPayload packStreamEntry(const StreamEntry& entry) {
  StreamPayload p;
  p.bytes = encodeStreamEntry(entry);
  if (p.bytes.size() < 64) return p;  // too small to gain anything
  uLongf size = compressBound(static_cast<uLong>(p.bytes.size()));
  std::vector<std::uint8_t> deflated(size);
  if (compress2(deflated.data(), &size, p.bytes.data(), static_cast<uLong>(p.bytes.size()), Z_BEST_COMPRESSION) != Z_OK ||
      size >= p.bytes.size())
    return p;
  deflated.resize(size);
  p.encoding = net::StreamEncoding::Deflate;
  p.bytes = std::move(deflated);
  return p;
}

StreamEntry unpackStreamEntry(net::StreamEncoding encoding, std::span<const std::uint8_t> bytes) {
  if (encoding == net::StreamEncoding::Plain) return decodeStreamEntry(bytes);
  // One byte more than the largest entry: a payload that fills it inflates too far.
  std::vector<std::uint8_t> out(kMaxStreamEntryBytes + 1);
  uLongf size = static_cast<uLongf>(out.size());
  const int rc = uncompress(out.data(), &size, bytes.data(), static_cast<uLong>(bytes.size()));
  if (rc == Z_BUF_ERROR && size == out.size())
    throw DecodeError("stream payload: inflates to more than " + std::to_string(kMaxStreamEntryBytes) + " bytes");
  if (rc != Z_OK) throw DecodeError("stream payload: not valid deflated data (zlib error " + std::to_string(rc) + ")");
  if (size > kMaxStreamEntryBytes)
    throw DecodeError("stream payload: inflates to more than " + std::to_string(kMaxStreamEntryBytes) + " bytes");
  return decodeStreamEntry(std::span<const std::uint8_t>(out.data(), size));
}

}  // namespace kumite
