// The fault script: its parser and the catalogue of named presets.

#include "faults.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace kumite::desync {
namespace {

struct Preset {
  const char* name;
  const char* text;
};

// The catalogue. The first comment line of each is what it proves (README, "Presets").
constexpr Preset kPresets[] = {
    {"clean",
     "# proves: over a clean loopback path the peers stay in lockstep and agree bit for bit\n"
     "frames 600\n"},
    {"lossy",
     "# proves: loss, duplication and reordering below ENet change nothing in the states\n"
     "frames 600\nnet latency=30 jitter=10 loss=0.05 duplicate=0.02 reorder=0.05\n"},
    {"mobile",
     "# proves: a mobile path (150 ms +- 40 ms, 10% loss) raises the input delay but never desyncs\n"
     "frames 600\nnet latency=150 jitter=40 loss=0.10\n"},
    {"freeze",
     "# proves: a joiner stopped for 3 s stalls the host, not the match; the delay comes back within 3 s\n"
     "frames 600\nfreeze join at=4 for=3\n"},
    {"blackout",
     "# proves: 2 s with every datagram lost both ways is survived; the delay comes back within 3 s\n"
     "frames 600\nnet latency=20 jitter=5\nblackout at=4 for=2\n"},
    {"perturb-every-10s",
     "# proves: drift injected every 10 s is detected at the next hash check and corrected every time\n"
     "frames 900\nperturb host field=f0.upper_arm_r.vel.y eps=1e-6 every=300 from=100\n"
     "perturb join field=f1.rail.vel eps=1e-6 every=300 from=250\n"},
    {"kill-joiner",
     "# proves: a joiner that vanishes is noticed within the timeout; the host ends cleanly and keeps its record\n"
     "frames 900\nkill join at=4\n"},
    {"cross-build",
     "# proves: peers from two builds (--peer-binary A --peer-binary B) that drift are repaired by snapshots\n"
     "frames 900\nexpect-desyncs\n"},
};

double number(const std::string& v, const std::string& what) {
  double d = 0;
  const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
  if (v.empty() || ec != std::errc() || p != v.data() + v.size() || !std::isfinite(d))
    throw std::invalid_argument(what + ": '" + v + "' is not a number");
  return d;
}

std::uint64_t whole(const std::string& v, const std::string& what) {
  std::uint64_t d = 0;
  const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
  if (v.empty() || ec != std::errc() || p != v.data() + v.size())
    throw std::invalid_argument(what + ": '" + v + "' is not a whole number");
  return d;
}

PeerRole role(const std::string& w, const std::string& where) {
  if (w == "host") return PeerRole::Host;
  if (w == "join") return PeerRole::Join;
  throw std::invalid_argument(where + ": the peer is 'host' or 'join', not '" + w + "'");
}

}  // namespace

const char* roleName(PeerRole r) { return r == PeerRole::Host ? "host" : "join"; }

std::vector<std::uint32_t> FaultScript::perturbFrames(PeerRole peer, std::uint32_t last) const {
  std::vector<std::uint32_t> out;
  for (const PerturbFault& p : perturbs) {
    if (p.peer != peer) continue;
    for (std::uint64_t f = p.frame; f <= last; f += p.every) {
      out.push_back(static_cast<std::uint32_t>(f));
      if (p.every == 0) break;
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool FaultScript::kills() const { return kills(PeerRole::Host) || kills(PeerRole::Join); }

bool FaultScript::kills(PeerRole peer) const {
  for (const TimedFault& t : timed)
    if (t.kind == TimedFault::Kind::Kill && t.peer == peer) return true;
  return false;
}

FaultScript parseFaultScript(const std::string& text, const std::string& name) {
  FaultScript s;
  s.name = name;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const std::string where = name + ":" + std::to_string(line);
    std::istringstream words(raw.substr(0, raw.find('#')));
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (w.empty()) continue;
    // key=value arguments after the leading words
    std::map<std::string, std::string> kv;
    std::vector<std::string> plain;
    for (std::size_t i = 1; i < w.size(); ++i) {
      const auto eq = w[i].find('=');
      if (eq == std::string::npos)
        plain.push_back(w[i]);
      else if (!kv.emplace(w[i].substr(0, eq), w[i].substr(eq + 1)).second)
        throw std::invalid_argument(where + ": '" + w[i].substr(0, eq) + "' given twice");
    }
    auto take = [&](const std::string& key, bool required) -> std::optional<std::string> {
      const auto it = kv.find(key);
      if (it == kv.end()) {
        if (required) throw std::invalid_argument(where + ": '" + w[0] + "' needs " + key + "=...");
        return std::nullopt;
      }
      std::string v = it->second;
      kv.erase(it);
      return v;
    };
    auto seconds = [&](const std::string& key) {
      const double v = number(*take(key, true), where + " " + key);
      if (!(v >= 0 && v <= 86400)) throw std::invalid_argument(where + ": " + key + " must be 0 to 86400 seconds");
      return v;
    };
    auto needPlain = [&](std::size_t n) {
      if (plain.size() != n)
        throw std::invalid_argument(where + ": '" + w[0] + "' takes " + std::to_string(n) +
                                    " plain word(s) before its key=value arguments");
    };
    const std::string& cmd = w[0];
    if (cmd == "frames") {
      needPlain(1);
      const auto v = whole(plain[0], where + " frames");
      if (v < 1 || v > 10'000'000) throw std::invalid_argument(where + ": frames must be 1 to 10000000");
      s.frames = static_cast<std::uint32_t>(v);
    } else if (cmd == "seed") {
      needPlain(1);
      s.seed = whole(plain[0], where + " seed");
    } else if (cmd == "net") {
      needPlain(0);
      auto prob = [&](const char* key, double& out) {
        if (const auto v = take(key, false)) {
          out = number(*v, where + " " + key);
          if (!(out >= 0 && out <= 1)) throw std::invalid_argument(where + ": " + key + " is a probability, 0 to 1");
        }
      };
      auto ms = [&](const char* key, double& out) {
        if (const auto v = take(key, false)) {
          out = number(*v, where + " " + key);
          if (!(out >= 0 && out <= 10000)) throw std::invalid_argument(where + ": " + key + " must be 0 to 10000 ms");
        }
      };
      ms("latency", s.net.latency_ms);
      ms("jitter", s.net.jitter_ms);
      prob("loss", s.net.loss);
      prob("duplicate", s.net.duplicate);
      prob("reorder", s.net.reorder);
    } else if (cmd == "blackout") {
      needPlain(0);
      TimedFault t;
      t.kind = TimedFault::Kind::Blackout;
      t.at_s = seconds("at");
      t.for_s = seconds("for");
      if (t.for_s <= 0) throw std::invalid_argument(where + ": for must be above 0");
      s.timed.push_back(t);
    } else if (cmd == "freeze" || cmd == "kill") {
      needPlain(1);
      TimedFault t;
      t.kind = cmd == "freeze" ? TimedFault::Kind::Freeze : TimedFault::Kind::Kill;
      t.peer = role(plain[0], where);
      t.at_s = seconds("at");
      if (cmd == "freeze") {
        t.for_s = seconds("for");
        if (t.for_s <= 0) throw std::invalid_argument(where + ": for must be above 0");
      }
      s.timed.push_back(t);
    } else if (cmd == "perturb") {
      needPlain(1);
      PerturbFault p;
      p.peer = role(plain[0], where);
      p.field = *take("field", true);
      if (const auto v = take("eps", false)) p.eps = number(*v, where + " eps");
      if (p.eps == 0) throw std::invalid_argument(where + ": eps must not be 0");
      const auto frame = take("frame", false), every = take("every", false), from = take("from", false);
      if (frame && (every || from)) throw std::invalid_argument(where + ": give frame=F, or every=N [from=F]");
      if (!frame && !every) throw std::invalid_argument(where + ": perturb needs frame=F or every=N");
      if (frame) p.frame = static_cast<std::uint32_t>(whole(*frame, where + " frame"));
      if (every) {
        p.every = static_cast<std::uint32_t>(whole(*every, where + " every"));
        if (p.every < 1) throw std::invalid_argument(where + ": every must be at least 1 frame");
        p.frame = from ? static_cast<std::uint32_t>(whole(*from, where + " from")) : p.every;
      }
      if (p.frame < 1) throw std::invalid_argument(where + ": perturbations start at frame 1 or later");
      s.perturbs.push_back(p);
    } else if (cmd == "expect-desyncs") {
      needPlain(0);
      s.expect_desyncs = true;
    } else {
      throw std::invalid_argument(where + ": unknown statement '" + cmd +
                                  "' (frames, seed, net, blackout, freeze, kill, perturb, expect-desyncs)");
    }
    if (!kv.empty()) throw std::invalid_argument(where + ": '" + cmd + "' does not take " + kv.begin()->first + "=");
  }
  return s;
}

const std::vector<std::string>& presetNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Preset& p : kPresets) n.emplace_back(p.name);
    return n;
  }();
  return names;
}

std::string presetScript(const std::string& name) {
  for (const Preset& p : kPresets)
    if (name == p.name) return p.text;
  return {};
}

}  // namespace kumite::desync
