#pragma once
// Where a copy of a match stream goes besides the screen: a Redis stream (--publish), a
// record file (--record). The host's spectator hub hands a sink its delayed stream; a
// spectator hands it every entry it receives, in stream order.

#include "game/match_stream.h"

namespace kumite {

/// Takes match stream entries in stream order.
class StreamSink {
 public:
  virtual ~StreamSink() = default;
  /// The next entry of the stream. Must not block for long: the caller runs the match.
  virtual void put(const StreamEntry& entry) = 0;
};

}  // namespace kumite
