#pragma once
// One player connection's lockstep traffic once its handshake is done (GGPO's UdpProtocol):
// it owns this side's outgoing action queue, its resends and the other side's
// acknowledgements, and the intake of the other side's frames and its acknowledgements of
// them. It hands the session finished frames: a frame is finished once both fighters'
// actions for it are known, and then it never changes. Everything else a connection carries
// (hashes, snapshots, control, goodbyes) is the session's business.
//
// The channel is pure bookkeeping over a Send function, with the clock passed in: no socket,
// no thread, so its rules are unit-tested without a network.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "net/lockstep.h"
#include "net/wire.h"

namespace kumite::net {

/// Puts one message on the wire to the other side of a connection; false when it could not.
using Send = std::function<bool(const Message&)>;

/// Both fighters' inputs of one frame, final.
struct FinishedFrame {
  std::uint32_t frame = 0;
  std::array<Action, 2> actions;                             ///< fighter 0 (the host) first
  std::array<std::array<std::uint8_t, kHudBytes>, 2> hud{};  ///< each fighter's HUD bytes sent with it
};

/// How a channel starts: which fighter this side plays and the frames both sides assume.
struct ChannelConfig {
  int local_fighter = 0;                   ///< 0 host, 1 joiner
  std::uint32_t prefill_frames = 0;        ///< the handshake's input delay
  std::array<Action, 2> prefill{};         ///< each fighter's action of the prefilled frames
  std::uint32_t max_frames_ahead = 128;    ///< a remote frame further ahead of the session is a protocol error
  std::size_t packet_budget_bytes = 1200;  ///< an Actions packet stays under ENet's ~1400-byte MTU
};

/// The lockstep traffic of one player connection.
class PlayerChannel {
 public:
  /// A channel sending through `send`.
  PlayerChannel(Send send, const ChannelConfig& config);

  /// Queues this side's next frame (frames come in order); sendBacklog() puts it on the wire.
  void push(FrameAction frame);
  /// Sends every frame the other side has not acknowledged (as many as fit in one packet).
  void sendBacklog(double now_ms);
  /// Repeats the backlog when nothing went out for `resend_ms`, and acknowledges what arrived.
  void pump(double now_ms, double resend_ms);

  /// What receive(Actions) found.
  struct Intake {
    int fresh = 0;      ///< frames new to this side
    std::string error;  ///< the other side broke the protocol (empty: fine)
  };
  /// Takes the other side's actions; `session_frame` is the frame the session stands at.
  Intake receive(const Actions& actions, std::uint32_t session_frame);
  /// Takes the other side's acknowledgement of this side's frames.
  void receive(const Ack& ack);

  /// The frames finished since the last call, in order.
  std::vector<FinishedFrame> takeFinished();
  /// This side's frames, as sent.
  const ActionStream& local() const { return local_; }
  /// The other side's frames, as received.
  const ActionStream& remote() const { return remote_; }
  /// This side's frames waiting for an acknowledgement.
  std::size_t backlog() const { return out_.size(); }

 private:
  Send send_;
  ChannelConfig config_;
  ActionStream local_, remote_;
  OutQueue out_;
  std::uint32_t next_finished_ = 0;
  bool ack_due_ = false;
  double last_send_ms_ = -1e300;
};

}  // namespace kumite::net
