// kumite-netcond: a UDP proxy that adds seeded latency, jitter, loss, duplication and
// reordering between two programs, for testing network play on one machine.

#include <cerrno>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <sys/signalfd.h>
#include <unistd.h>
#include <vector>

#include "../../src/app/cli.h"
#include "conditioner.h"
#include "kumite/version.h"
#include "net/endpoint.h"

namespace po = boost::program_options;
using kumite::app::UsageError;
using kumite::netcond::Conditioner;
using kumite::netcond::FlowStats;
using kumite::netcond::ProxyConfig;
using kumite::netcond::ProxyStats;

namespace {

// Unsigned numbers are parsed here, not by Boost: lexical_cast turns "-1" into a huge value.
std::uint64_t parseUnsigned(const std::string& text, const char* option, std::uint64_t max) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v > max)
    throw UsageError("--" + std::string(option) + ": '" + text + "' is not a whole number from 0 to " + std::to_string(max));
  return v;
}

po::options_description options() {
  po::options_description o("kumite-netcond options");
  o.add_options()("help,h", "show this help")("listen", po::value<std::string>()->value_name("PORT")->required(),
                                              "UDP port clients send to (0: any free port, printed)")(
      "forward", po::value<std::string>()->value_name("HOST[:PORT]")->required(), "where datagrams go (default port 7777)")(
      "bind", po::value<std::string>()->value_name("ADDR")->default_value("127.0.0.1"), "local address to listen on")(
      "latency", po::value<double>()->value_name("MS")->default_value(0), "delay added to every datagram, ms")(
      "jitter", po::value<double>()->value_name("MS")->default_value(0), "uniform ±MS on top of the latency")(
      "loss", po::value<double>()->value_name("P")->default_value(0), "probability a datagram is dropped")(
      "duplicate", po::value<double>()->value_name("P")->default_value(0), "probability a datagram is sent twice")(
      "reorder", po::value<double>()->value_name("P")->default_value(0), "probability a datagram is held back (reordered)")(
      "reorder-delay", po::value<double>()->value_name("MS")->default_value(20), "how long a reordered datagram is held back")(
      "seed", po::value<std::string>()->value_name("S")->default_value("1"), "seed of the fault decisions")(
      "duration", po::value<double>()->value_name("S"), "stop after S seconds (default: until SIGINT/SIGTERM)")(
      "blackout-at", po::value<double>()->value_name("S"),
      "a blackout starts S seconds after the start: every datagram dropped, both ways")(
      "blackout-for", po::value<double>()->value_name("T"),
      "a blackout lasts T seconds (needed with --blackout-at; on SIGUSR1 without it: until SIGUSR2)")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the summary as JSON to FILE");
  return o;
}

std::string flowLine(const char* name, const FlowStats& f) {
  std::ostringstream s;
  s << "  " << name << ": in " << f.in << " out " << f.out << " dropped " << f.dropped << " duplicated " << f.duplicated
    << " reordered " << f.reordered << " blacked out " << f.blacked_out << " failed " << f.failed << " queued " << f.queued
    << " mean delay " << f.meanDelayMs() << " ms\n";
  return s.str();
}

nlohmann::ordered_json flowJson(const FlowStats& f) {
  return {{"in", f.in},
          {"out", f.out},
          {"dropped", f.dropped},
          {"duplicated", f.duplicated},
          {"reordered", f.reordered},
          {"blacked_out", f.blacked_out},
          {"failed", f.failed},
          {"queued", f.queued},
          {"mean_delay_ms", f.meanDelayMs()}};
}

nlohmann::ordered_json summaryJson(const ProxyConfig& c, const std::string& forward, const ProxyStats& st, std::uint16_t port,
                                   double seconds, int blackouts) {
  return {{"listen", c.listen_address + ":" + std::to_string(port)},
          {"forward", forward},
          {"seconds", seconds},
          {"faults",
           {{"latency_ms", c.faults.latency_ms},
            {"jitter_ms", c.faults.jitter_ms},
            {"loss", c.faults.loss},
            {"duplicate", c.faults.duplicate},
            {"reorder", c.faults.reorder},
            {"reorder_delay_ms", c.faults.reorder_delay_ms},
            {"seed", c.faults.seed}}},
          {"blackouts", blackouts},
          {"clients", st.clients},
          {"refused_clients", st.refused_clients},
          {"to_server", flowJson(st.to_server)},
          {"to_client", flowJson(st.to_client)},
          {"mean_added_delay_ms", st.meanDelayMs()}};
}

int run(const std::vector<std::string>& args) {
  const po::options_description opts = options();
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << "usage: kumite-netcond --listen PORT --forward HOST[:PORT] [faults]\n\n"
                   "A UDP proxy for testing network play: clients send to PORT, datagrams go on to HOST:PORT\n"
                   "and replies come back, each delayed, dropped, duplicated or reordered by seeded decisions.\n\n"
                << opts
                << "\nBlackouts: --blackout-at S --blackout-for T at a time; SIGUSR1 starts one (lasting --blackout-for T,\n"
                   "or until SIGUSR2), SIGUSR2 ends one. Each start and end is printed with its time.\n";
      return 0;
    }
  const po::variables_map vm = kumite::app::parseArgs(args, opts);

  ProxyConfig c;
  c.listen_address = vm["bind"].as<std::string>();
  c.listen_port = static_cast<std::uint16_t>(parseUnsigned(vm["listen"].as<std::string>(), "listen", 65535));
  const std::string forward_text = vm["forward"].as<std::string>();
  try {
    const kumite::net::Endpoint e = kumite::net::parseEndpoint(forward_text);
    c.forward_host = e.host;
    c.forward_port = e.port;
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--forward ") + e.what());
  }
  c.faults.latency_ms = vm["latency"].as<double>();
  c.faults.jitter_ms = vm["jitter"].as<double>();
  c.faults.loss = vm["loss"].as<double>();
  c.faults.duplicate = vm["duplicate"].as<double>();
  c.faults.reorder = vm["reorder"].as<double>();
  c.faults.reorder_delay_ms = vm["reorder-delay"].as<double>();
  c.faults.seed = parseUnsigned(vm["seed"].as<std::string>(), "seed", UINT64_MAX);
  if (const std::string p = c.faults.problem(); !p.empty()) throw UsageError(p);
  std::optional<double> blackout_at, blackout_for;
  if (vm.count("blackout-at")) {
    blackout_at = vm["blackout-at"].as<double>();
    if (!(*blackout_at >= 0 && *blackout_at <= 1e7)) throw UsageError("--blackout-at must be a number of seconds from 0 on");
    if (!vm.count("blackout-for")) throw UsageError("--blackout-at needs --blackout-for T (how long the blackout lasts)");
  }
  if (vm.count("blackout-for")) {
    blackout_for = vm["blackout-for"].as<double>();
    if (!(*blackout_for > 0 && *blackout_for <= 1e7)) throw UsageError("--blackout-for must be a positive number of seconds");
  }
  double duration = 0;
  if (vm.count("duration")) {
    duration = vm["duration"].as<double>();
    if (!(duration > 0 && duration <= 1e7)) throw UsageError("--duration must be a positive number of seconds");
  }

  // SIGINT and SIGTERM arrive on a file descriptor the loop polls: no handler, no global flag.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGUSR1);
  sigaddset(&stop_signals, SIGUSR2);
  if (sigprocmask(SIG_BLOCK, &stop_signals, nullptr) != 0) throw std::runtime_error("cannot block SIGINT/SIGTERM");
  const int signal_fd = signalfd(-1, &stop_signals, SFD_CLOEXEC);
  if (signal_fd < 0) throw std::runtime_error("cannot create a signalfd");

  Conditioner proxy(c);
  std::printf("kumite-netcond: listening on %s:%u, forwarding to %s:%u\n", c.listen_address.c_str(), unsigned(proxy.port()),
              c.forward_host.c_str(), unsigned(c.forward_port));
  std::fflush(stdout);

  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  std::optional<double> blackout_ends;  // when the blackout in force ends (none: at SIGUSR2)
  int blackouts = 0;
  auto blackout = [&](bool on, const char* why) {
    if (on == proxy.blackout()) return;
    proxy.setBlackout(on);
    blackouts += on;
    std::printf("kumite-netcond: blackout %s at %.3f s (%s)\n", on ? "starts" : "ends", elapsed(), why);
    std::fflush(stdout);
  };
  for (;;) {
    int timeout_ms = 100;
    const double now = elapsed();
    if (duration > 0) {
      const double left = duration - now;
      if (left <= 0) break;
      timeout_ms = std::min(timeout_ms, static_cast<int>(left * 1000) + 1);
    }
    if (blackout_at && now >= *blackout_at) {
      blackout(true, "--blackout-at");
      blackout_ends = *blackout_at + *blackout_for;
      blackout_at.reset();
    }
    if (blackout_ends && now >= *blackout_ends) {
      blackout(false, "its time is up");
      blackout_ends.reset();
    }
    for (const std::optional<double>& t : {blackout_at, blackout_ends})
      if (t) timeout_ms = std::min(timeout_ms, std::max(1, static_cast<int>((*t - now) * 1000) + 1));
    if (!proxy.poll(timeout_ms, signal_fd)) continue;
    signalfd_siginfo info{};
    if (::read(signal_fd, &info, sizeof info) != static_cast<ssize_t>(sizeof info)) continue;
    if (info.ssi_signo == SIGUSR1) {
      blackout(true, "SIGUSR1");
      blackout_ends.reset();
      if (blackout_for) blackout_ends = elapsed() + *blackout_for;
    } else if (info.ssi_signo == SIGUSR2) {
      blackout(false, "SIGUSR2");
      blackout_ends.reset();
    } else {
      break;  // SIGINT or SIGTERM
    }
  }
  ::close(signal_fd);

  const ProxyStats st = proxy.stats();
  const double seconds = elapsed();
  std::printf("kumite-netcond: %.1f s, %llu clients, %d blackouts\n", seconds, static_cast<unsigned long long>(st.clients),
              blackouts);
  std::cout << flowLine("to server", st.to_server) << flowLine("to client", st.to_client) << "  mean added delay "
            << st.meanDelayMs() << " ms\n";
  if (vm.count("json"))
    kumite::app::writeJson(vm["json"].as<std::string>(), summaryJson(c, forward_text, st, proxy.port(), seconds, blackouts));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (kumite::wantsVersion(args)) {
      std::cout << kumite::versionLine("kumite-netcond") << "\n";
      return 0;
    }
    return run(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kumite-netcond: %s\nTry 'kumite-netcond --help'.\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "kumite-netcond: %s\nTry 'kumite-netcond --help'.\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kumite-netcond: %s\n", e.what());
    return 1;
  }
}
