// kumite-test-intruder: misbehaves at a Kumite host for peer_test.sh. Modes:
//   garbage   connect over ENet and send random bytes; expects to be dropped
//   udp       send raw random UDP datagrams (no ENet at all) for a while
//   early     connect and send Actions before any Hello; expects to be dropped
//   spectator watch as a spectator, then send what only players may send (Actions, a
//             Snapshot, speed and pause Controls, a StateHash, an Ack); expects to stay
//             connected and to keep getting the stream (the host ignores and counts them)
//   version   say Hello in protocol version 99; prints the Refuse reason
//   rogue     complete the handshake as the joiner, then send garbage as the opponent
// Prints one line per outcome ("refused: ...", "dropped", "welcomed", "sent N") and exits 0
// when the host reacted as expected, 1 otherwise. Usage: kumite-test-intruder MODE HOST:PORT

#include <arpa/inet.h>
#include <chrono>
#include <cstdio>
#include <netinet/in.h>
#include <random>
#include <string>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>

#include "game/stream_payload.h"
#include "kumite/sim/model.h"
#include "net/endpoint.h"
#include "net/transport.h"
#include "net/wire.h"

using namespace kumite;
using namespace kumite::net;
using Clock = std::chrono::steady_clock;

namespace {

std::vector<std::uint8_t> noise(std::mt19937& rng, std::size_t max_len) {
  std::vector<std::uint8_t> b(1 + rng() % max_len);
  for (auto& x : b) x = static_cast<std::uint8_t>(rng());
  if (b[0] >= 1 && b[0] <= 14) b[0] = static_cast<std::uint8_t>(100 + b[0]);  // never a valid type by chance
  return b;
}

int rawUdp(const Endpoint& to) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(to.port);
  inet_pton(AF_INET, to.host.c_str(), &a.sin_addr);
  std::mt19937 rng(7);
  int sent = 0;
  for (int i = 0; i < 300; ++i) {
    const auto b = noise(rng, 600);
    if (sendto(fd, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&a), sizeof a) > 0) ++sent;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  close(fd);
  std::printf("sent %d datagrams\n", sent);
  return 0;
}

// Services `t` until `done` says so or `seconds` pass; true if done.
template <typename F>
bool pumpUntil(Transport& t, double seconds, F&& done) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end)
    for (const auto& e : t.service(5))
      if (done(e)) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: kumite-test-intruder garbage|udp|early|spectator|version|rogue HOST:PORT\n");
    return 2;
  }
  const std::string mode = argv[1];
  const Endpoint to = parseEndpoint(argv[2]);
  if (mode == "udp") return rawUdp(to);

  TransportConfig cfg;
  cfg.timeout_ms = 3000;
  Transport t = Transport::client(cfg);
  const PeerId host = t.connect(to);
  if (!pumpUntil(t, 5, [](const TransportEvent& e) { return e.kind == TransportEvent::Kind::Connected; })) {
    std::printf("could not connect\n");
    return 1;
  }
  std::mt19937 rng(11);
  bool dropped = false;
  std::string refused;
  auto watch = [&](const TransportEvent& e) {
    if (e.kind == TransportEvent::Kind::Disconnected) dropped = true;
    if (e.kind == TransportEvent::Kind::Received) {
      try {
        if (const auto m = decode(e.bytes); std::holds_alternative<Refuse>(m)) refused = std::get<Refuse>(m).reason;
      } catch (const DecodeError&) {
      }
    }
    return dropped;
  };

  if (mode == "garbage" || mode == "early") {
    for (int i = 0; i < 40 && !dropped; ++i) {
      if (mode == "garbage") {
        t.send(host, 0, noise(rng, 300), i % 2 == 0);
      } else {
        Actions a;
        a.frames.push_back(FrameAction{});
        t.send(host, 0, encode(a), false);
      }
      pumpUntil(t, 0.05, watch);
    }
    pumpUntil(t, 3, watch);
    std::printf(dropped ? "dropped\n" : "still connected\n");
    return dropped ? 0 : 1;
  }

  Hello hello;
  hello.name = "intruder";
  hello.role = mode == "spectator" ? Role::Spectator : Role::Player;
  if (mode == "rogue" || mode == "spectator") hello.model_hash = loadModel(defaultDataDir()).hash();  // convincing
  std::vector<std::uint8_t> bytes = encode(hello);
  if (mode == "version") bytes[5] = 99, bytes[6] = 0;  // type, magic, then the version
  t.send(host, 1, bytes, true);

  if (mode == "spectator") {
    bool welcomed = false;
    int streamed = 0;
    std::uint32_t held = 0;
    auto follow = [&](const TransportEvent& e) {
      if (e.kind == TransportEvent::Kind::Disconnected) dropped = true;
      if (e.kind != TransportEvent::Kind::Received) return false;
      try {
        const auto m = decode(e.bytes);
        welcomed |= std::holds_alternative<Welcome>(m);
        if (const auto* r = std::get_if<Refuse>(&m)) refused = r->reason;
        if (const auto* st = std::get_if<Stream>(&m)) {
          // Acknowledge like a spectator, so only the messages below can get it dropped.
          ++streamed;
          const StreamEntry entry = unpackStreamEntry(st->encoding, st->payload);
          if (const auto* snap = std::get_if<StreamSnapshot>(&entry)) held = snap->frame;
          if (const auto* f = std::get_if<StreamFrames>(&entry)) held = f->endFrame();
          t.send(host, 0, encode(StreamAck{held, false}), false);
        }
      } catch (const DecodeError&) {
      }
      return false;
    };
    pumpUntil(t, 3, follow);
    if (!welcomed) {
      std::printf("not welcomed: %s\n", refused.c_str());
      return 1;
    }
    std::printf("welcomed as a spectator\n");
    Actions a;
    for (std::uint32_t f = 0; f < 4; ++f) {
      FrameAction fa;
      fa.frame = 200 + f;
      fa.action.rail = 1000;
      a.frames.push_back(fa);
    }
    Snapshot snap;
    snap.frame = 1;
    snap.state.assign(64, 0x5a);
    const std::vector<Message> rogue = {a,       snap, Control{0, 0.12f, false}, Control{0, 1.0f, true}, StateHash{30, 0xbad},
                                        Ack{500}};
    int sent = 0;
    for (int round = 0; round < 5; ++round)
      for (const Message& m : rogue) {
        const MessageType type = typeOf(m);
        const bool fast = type == MessageType::Actions || type == MessageType::Ack;
        sent += t.send(host, fast ? 0 : 1, encode(m), !fast) ? 1 : 0;
        pumpUntil(t, 0.02, follow);
      }
    std::printf("sent %d messages only players may send\n", sent);
    const int before = streamed;
    pumpUntil(t, 3, follow);
    std::printf("%s; %d stream messages in all, %d after them\n", dropped ? "dropped" : "still connected", streamed,
                streamed - before);
    return !dropped && streamed > before ? 0 : 1;
  }

  if (mode == "rogue") {
    bool welcomed = false;
    pumpUntil(t, 5, [&](const TransportEvent& e) {
      if (e.kind == TransportEvent::Kind::Received) {
        try {
          const auto m = decode(e.bytes);
          if (const auto* p = std::get_if<Ping>(&m)) t.send(host, 0, encode(Pong{p->sequence, p->sent_us}), false);
          welcomed |= std::holds_alternative<Welcome>(m);
          if (const auto* r = std::get_if<Refuse>(&m)) refused = r->reason;
        } catch (const DecodeError&) {
        }
      }
      return welcomed || !refused.empty() || e.kind == TransportEvent::Kind::Disconnected;
    });
    if (!welcomed) {
      std::printf("not welcomed: %s\n", refused.c_str());
      return 1;
    }
    std::printf("welcomed\n");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    t.send(host, 1, noise(rng, 100), true);
    pumpUntil(t, 3, watch);
    std::printf(dropped ? "dropped\n" : "still connected\n");
    return dropped ? 0 : 1;
  }

  pumpUntil(t, 3, watch);
  if (refused.empty()) {
    std::printf("not refused\n");
    return 1;
  }
  std::printf("refused: %s\n", refused.c_str());
  return 0;
}
