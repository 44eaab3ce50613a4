#pragma once
// One spectator's connection on the host, once welcomed (the spectator's counterpart of
// PlayerChannel): it sends the delayed match stream as Stream messages on the reliable
// channel, takes the spectator's StreamAcks, and keeps the figures that decide whether the
// spectator keeps up: how long the oldest unacknowledged payload has waited, and what was
// sent. A spectator's other messages are only counted here (the first of each kind is
// reported once): a spectator can watch, nothing else.

#include <cstdint>
#include <deque>
#include <set>
#include <string>
#include <vector>

#include "net/channel.h"
#include "net/wire.h"

namespace kumite::net {

/// The figures of one spectator connection.
struct SpectatorFigures {
  std::string name;
  std::string address;
  double seconds = 0;               ///< connected for
  std::uint64_t payload_bytes = 0;  ///< Stream message bytes sent (ENet's headers not included)
  std::uint32_t acked_frame = 0;    ///< the spectator holds every stream frame below this
  int snapshots = 0;                ///< snapshots sent (the first, and one per resync)
  int ignored = 0;                  ///< messages it sent that a spectator may not send
};

/// The stream traffic of one spectator.
class SpectatorChannel {
 public:
  /// A channel sending through `send`, opened at `now_s`.
  SpectatorChannel(Send send, std::string name, std::string address, double now_s);

  /// Sends one stream payload that holds the stream up to (not including) frame `end_frame`.
  /// False when the transport refused it.
  bool send(StreamEncoding encoding, std::vector<std::uint8_t> payload, std::uint32_t end_frame, double now_s);
  /// Counts a snapshot among what was sent.
  void countSnapshot() { ++figures_.snapshots; }
  /// Takes the spectator's acknowledgement; true when it asks for a new snapshot.
  bool receive(const StreamAck& ack);
  /// Counts a message a spectator may not send; true for the first of its kind (log it once).
  bool ignore(MessageType type);

  /// Seconds the oldest unacknowledged payload has waited at `now_s` (0: all acknowledged).
  double lagSeconds(double now_s) const;
  /// The figures so far, at `now_s`.
  SpectatorFigures figures(double now_s) const;
  /// True when the spectator has acknowledged everything sent.
  bool allAcknowledged() const { return in_flight_.empty(); }
  /// The newest frame sent (the end of the newest payload).
  std::uint32_t sentFrame() const { return sent_frame_; }

 private:
  struct InFlight {
    std::uint32_t end_frame;
    double sent_s;
  };
  Send send_;
  SpectatorFigures figures_;
  double opened_s_;
  std::uint32_t sent_frame_ = 0;
  std::deque<InFlight> in_flight_;
  std::set<MessageType> ignored_kinds_;
};

}  // namespace kumite::net
