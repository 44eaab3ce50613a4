#pragma once
// What a spectator channel's Stream message carries: one match stream entry, encoded by the
// stream's own codec (match_stream.h) and deflated (zlib) when that makes it smaller. The
// entry codec stays the stream's; this file only wraps its bytes for the wire.

#include <cstdint>
#include <span>
#include <vector>

#include "game/match_stream.h"
#include "net/wire.h"

namespace kumite {

/// One entry ready for a Stream message.
struct StreamPayload {
  net::StreamEncoding encoding = net::StreamEncoding::Plain;
  std::vector<std::uint8_t> bytes;
};

/// `entry` encoded, deflated when that is smaller.
StreamPayload packStreamEntry(const StreamEntry& entry);

/// The entry of a Stream message's payload. Throws DecodeError when it does not inflate to at
/// most kMaxStreamEntryBytes or is not exactly one valid entry.
StreamEntry unpackStreamEntry(net::StreamEncoding encoding, std::span<const std::uint8_t> bytes);

}  // namespace kumite
