#include "net/stun.h"

#include <catch2/catch.hpp>

#include "net/hole_punch.h"

using namespace kumite::net;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

namespace {

const UdpAddress kServer{0x0B4D0901u, 3478};
const UdpAddress kServer2{0x0B4D0902u, 3478};

std::array<std::uint8_t, 12> transactionOf(const std::vector<std::uint8_t>& request) {
  std::array<std::uint8_t, 12> t{};
  std::copy(request.begin() + 8, request.begin() + 20, t.begin());
  return t;
}

}  // namespace

TEST_CASE("stun: a Binding request and response decode as RFC 5389 lays them out", "[nat]") {
  const std::array<std::uint8_t, 12> t{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  const auto request = encodeStunBindingRequest(t);
  REQUIRE(request.size() == 20);
  CHECK(request[0] == 0x00);
  CHECK(request[1] == 0x01);
  CHECK(request[4] == 0x21);
  CHECK(request[7] == 0x42);
  CHECK(looksLikeStun(request));
  CHECK_FALSE(decodeStunBindingResponse(request));  // a request is no response

  const auto response = encodeStunBindingResponse(t, {0x0B4D0102u, 40000}, kServer2);
  const auto r = decodeStunBindingResponse(response);
  REQUIRE(r);
  CHECK(r->transaction == t);
  REQUIRE(r->mapped);
  CHECK(*r->mapped == UdpAddress{0x0B4D0102u, 40000});
  REQUIRE(r->other);
  CHECK(*r->other == kServer2);
}

TEST_CASE("stun: a response of a real server decodes (RFC 5769 sample, IPv4)", "[nat]") {
  // RFC 5769 2.2: XOR-MAPPED-ADDRESS 192.0.2.1:32853, with SOFTWARE, MESSAGE-INTEGRITY and
  // FINGERPRINT attributes around it that the decoder must step over.
  const std::vector<std::uint8_t> sample = {
      0x01, 0x01, 0x00, 0x3c, 0x21, 0x12, 0xa4, 0x42, 0xb7, 0xe7, 0xa7, 0x01, 0xbc, 0x34, 0xd6, 0x86, 0xfa, 0x87, 0xdf, 0xae,
      0x80, 0x22, 0x00, 0x0b, 0x74, 0x65, 0x73, 0x74, 0x20, 0x76, 0x65, 0x63, 0x74, 0x6f, 0x72, 0x20, 0x00, 0x20, 0x00, 0x08,
      0x00, 0x01, 0xa1, 0x47, 0xe1, 0x12, 0xa6, 0x43, 0x00, 0x08, 0x00, 0x14, 0x2b, 0x91, 0xf5, 0x99, 0xfd, 0x9e, 0x90, 0xc3,
      0x8c, 0x74, 0x89, 0xf9, 0x2a, 0xf9, 0xba, 0x53, 0xf0, 0x6b, 0xe7, 0xd7, 0x80, 0x28, 0x00, 0x04, 0xc0, 0x7d, 0x4c, 0x96};
  const auto r = decodeStunBindingResponse(sample);
  REQUIRE(r);
  REQUIRE(r->mapped);
  CHECK(r->mapped->text() == "192.0.2.1:32853");
  CHECK_FALSE(r->other);
}

TEST_CASE("stun: truncated and garbled responses are refused, never read past the end", "[nat]") {
  const std::array<std::uint8_t, 12> t{};
  const auto good = encodeStunBindingResponse(t, {0x01020304u, 5}, kServer2);
  for (std::size_t n = 0; n < good.size(); ++n) {
    const std::vector<std::uint8_t> cut(good.begin(), good.begin() + static_cast<long>(n));
    const auto r = decodeStunBindingResponse(cut);
    if (r) CHECK(n >= 20);  // a header whose length covers less may decode, without the cut attributes
  }
  std::vector<std::uint8_t> lying = good;
  lying[2] = 0x10;  // length far past the datagram
  CHECK_FALSE(decodeStunBindingResponse(lying));
  std::vector<std::uint8_t> bad_attribute = good;
  bad_attribute[23] = 0xF0;  // the first attribute claims 240 bytes
  CHECK_FALSE(decodeStunBindingResponse(bad_attribute));
}

TEST_CASE("stun: a query resends, takes its answer, and asks the server's second address", "[nat]") {
  const auto t0 = Clock::now();
  StunQuery q(kServer, 42, t0);
  auto out = q.poll(t0);
  REQUIRE(out.size() == 1);
  CHECK(out[0].peer == kServer);
  CHECK(q.poll(t0 + milliseconds(100)).empty());
  auto resend = q.poll(t0 + milliseconds(260));
  REQUIRE(resend.size() == 1);
  CHECK(resend[0].bytes == out[0].bytes);  // the same transaction
  // An answer from elsewhere or to another transaction is not taken.
  const auto t = transactionOf(out[0].bytes);
  CHECK_FALSE(q.onDatagram({{0x01010101u, 3478}, encodeStunBindingResponse(t, {1, 2})}, t0));
  auto other_t = t;
  other_t[0] ^= 1;
  CHECK_FALSE(q.onDatagram({kServer, encodeStunBindingResponse(other_t, {1, 2})}, t0));
  // The answer names a second address: the query asks it before it is done.
  REQUIRE(q.onDatagram({kServer, encodeStunBindingResponse(t, {0x0B4D0102u, 7777}, UdpAddress{kServer2.ipv4, 3479})},
                       t0 + milliseconds(300)));
  CHECK(q.state() == StunQuery::State::Asking);
  CHECK(q.rttMs() == Approx(300));
  auto second = q.poll(t0 + milliseconds(300));
  REQUIRE(second.size() == 1);
  CHECK(second[0].peer == kServer2);  // its other IP, the primary port
  REQUIRE(q.onDatagram({kServer2, encodeStunBindingResponse(transactionOf(second[0].bytes), {0x0B4D0102u, 7777})},
                       t0 + milliseconds(310)));
  CHECK(q.state() == StunQuery::State::Done);
  CHECK(q.mapped() == UdpAddress{0x0B4D0102u, 7777});
  REQUIRE(q.symmetric());
  CHECK_FALSE(*q.symmetric());
  CHECK_THAT(q.outcome(), Catch::Contains("keeps one port"));
}

TEST_CASE("stun: another port for the second address means a symmetric NAT", "[nat]") {
  const auto t0 = Clock::now();
  StunQuery q(kServer, 7, t0);
  const auto first = q.poll(t0);
  q.onDatagram({kServer, encodeStunBindingResponse(transactionOf(first[0].bytes), {0x0B4D0102u, 1024}, kServer2)}, t0);
  const auto second = q.poll(t0);
  q.onDatagram({kServer2, encodeStunBindingResponse(transactionOf(second[0].bytes), {0x0B4D0102u, 1025})}, t0);
  REQUIRE(q.symmetric());
  CHECK(*q.symmetric());
  CHECK_THAT(q.outcome(), Catch::Contains("symmetric"));
}

TEST_CASE("stun: a silent server fails the query in its timeout, with the reason", "[nat]") {
  const auto t0 = Clock::now();
  StunQuery q(kServer, 1, t0, {milliseconds(250), milliseconds(3000)});
  int sent = 0;
  for (int ms = 0; ms <= 3000; ms += 10) sent += static_cast<int>(q.poll(t0 + milliseconds(ms)).size());
  CHECK(q.state() == StunQuery::State::Failed);
  CHECK(sent == 4);  // 0, 250, 750, 1750 ms
  CHECK_THAT(q.outcome(), Catch::Contains("did not answer in 3000 ms"));
  // Only the first address answering leaves the result with the NAT behaviour unknown.
  StunQuery half(kServer, 2, t0);
  const auto first = half.poll(t0);
  half.onDatagram({kServer, encodeStunBindingResponse(transactionOf(first[0].bytes), {0x0B4D0102u, 9}, kServer2)}, t0);
  for (int ms = 0; ms <= 3100; ms += 100) half.poll(t0 + milliseconds(ms));
  CHECK(half.state() == StunQuery::State::Done);
  CHECK_FALSE(half.symmetric());
  CHECK_THAT(half.outcome(), Catch::Contains("unknown"));
}

TEST_CASE("hole punch: probes until an answer opens the path, with its round trip", "[nat]") {
  const UdpAddress peer{0x0B4D0202u, 40000};
  const auto t0 = Clock::now();
  HolePunch p(peer, 99, t0, {milliseconds(100), milliseconds(5000)});
  auto probes = p.poll(t0);
  REQUIRE(probes.size() == 1);
  CHECK(probes[0].peer == peer);
  CHECK(probes[0].bytes.size() == kProbeBytes);
  CHECK(p.poll(t0 + milliseconds(50)).empty());
  CHECK(p.poll(t0 + milliseconds(100)).size() == 1);
  // The other side's answer to our first probe, 20 ms later.
  const auto answer = answerProbe({peer, probes[0].bytes});
  REQUIRE(answer);
  std::vector<Datagram> replies;
  CHECK(p.onDatagram({peer, answer->bytes}, t0 + milliseconds(20), replies));
  CHECK(replies.empty());
  CHECK(p.state() == HolePunch::State::Open);
  CHECK(p.rttMs() == Approx(20).margin(0.01));
  CHECK(p.poll(t0 + milliseconds(300)).empty());  // open: probing stops
}

TEST_CASE("hole punch: a probe from the peer's NAT on another port moves the path there", "[nat]") {
  const UdpAddress peer{0x0B4D0202u, 40000};
  const UdpAddress real{0x0B4D0202u, 51234};
  const auto t0 = Clock::now();
  HolePunch p(peer, 5, t0);
  std::vector<Datagram> replies;
  CHECK(p.onDatagram({real, encodeProbe({false, 777, 1234})}, t0, replies));
  REQUIRE(replies.size() == 1);
  CHECK(replies[0].peer == real);
  CHECK(decodeProbe(replies[0].bytes)->answer);
  CHECK(decodeProbe(replies[0].bytes)->nonce == 777);
  CHECK(p.heardFromPeer());
  CHECK(p.path() == real);
  CHECK(p.poll(t0)[0].peer == real);
  // A stranger's probes and answers change nothing; a stale answer (another nonce) neither.
  replies.clear();
  CHECK(p.onDatagram({{0x01020304u, 1}, encodeProbe({true, 5, 0})}, t0, replies));
  CHECK(p.onDatagram({real, encodeProbe({true, 6, 0})}, t0, replies));
  CHECK(p.state() == HolePunch::State::Probing);
  CHECK_FALSE(p.onDatagram({real, std::vector<std::uint8_t>(kProbeBytes, 0)}, t0, replies));  // not a probe at all
}

TEST_CASE("hole punch: no answer fails it at its timeout", "[nat]") {
  const auto t0 = Clock::now();
  HolePunch p({0x0B4D0202u, 1}, 1, t0, {milliseconds(100), milliseconds(1000)});
  int sent = 0;
  for (int ms = 0; ms <= 1500; ms += 10) sent += static_cast<int>(p.poll(t0 + milliseconds(ms)).size());
  CHECK(p.state() == HolePunch::State::Failed);
  CHECK(sent == 10);
  CHECK(p.probesSent() == 10);
}

TEST_CASE("hole punch: probe datagrams are told from everything else", "[nat]") {
  const auto b = encodeProbe({false, 0x0102030405060708ull, 99});
  const auto d = decodeProbe(b);
  REQUIRE(d);
  CHECK_FALSE(d->answer);
  CHECK(d->nonce == 0x0102030405060708ull);
  CHECK(d->sent_us == 99);
  auto wrong = b;
  wrong[8] = 3;
  CHECK_FALSE(decodeProbe(wrong));
  CHECK_FALSE(decodeProbe(std::vector<std::uint8_t>(b.begin(), b.end() - 1)));
  CHECK_FALSE(looksLikeStun(b));
  CHECK_FALSE(decodeProbe(encodeStunBindingRequest({})));
}
