#include "client/client_options.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "kumite/command_line.h"

namespace po = boost::program_options;

namespace kumite::client {
namespace {

// The options a settings file may hold, described once for the command line (where the
// switches need no value) and once for the file (where every line has one).
void addSettingOptions(po::options_description& o, bool command_line) {
  const auto flag = [command_line] {
    auto* v = po::value<bool>()->value_name("BOOL");
    if (command_line) v->implicit_value(true, "");
    return v;
  };
  o.add_options()("ai", po::value<int>()->value_name("LEVEL"), "the AI's difficulty, 1 (easiest) to 3 (default 2)")(
      "speed", po::value<double>()->value_name("X"),
      "game speed, 0.12 to 1.0 of real time (default 0.2, which the paper's players liked best; keys 1-6 change it)")(
      "swap-buttons", flag(), "left mouse button drives the right hand and the right button the left hand")(
      "palette", po::value<std::string>()->value_name("NAME"),
      "HUD colours: standard (green punch, red hit) or colorblind (Okabe-Ito: blue punch, orange hit)")(
      "size", po::value<std::string>()->value_name("WxH"), "window size in pixels (default 1280x720)")(
      "fullscreen", flag(), "start in fullscreen (F11 switches)")("volume", po::value<int>()->value_name("PCT"),
                                                                  "sound volume, 0 to 100 (default 100)")(
      "mute", flag(), "no sound (the audio device is never opened)")(
      "replay-hits", flag(), "after each of your scoring hits, replay the last 3 s at normal speed (key I does it on demand)");
  // Kept by the menu, not typed: only the file has it.
  if (!command_line)
    o.add_options()("recent-hosts", po::value<std::string>(), "join addresses used last, newest first, separated by spaces");
  po::options_description keys(command_line ? "key bindings (also the settings file's [keys] section)" : "keys");
  for (const KeyAction& a : keyActions())
    keys.add_options()(("keys." + a.name).c_str(), po::value<std::string>()->value_name("KEY"),
                       (a.what + " (default " + keyName(a.defaults.front()) + ")").c_str());
  o.add(keys);
}

}  // namespace

std::optional<WindowSize> parseWindowSize(const std::string& text) {
  const auto x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= text.size()) return std::nullopt;
  const auto number = [](const std::string& s) -> std::optional<unsigned> {
    if (s.empty() || s.size() > 5 || s.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
    const unsigned v = static_cast<unsigned>(std::stoul(s));
    if (v < 320 || v > 7680) return std::nullopt;
    return v;
  };
  const auto w = number(text.substr(0, x)), h = number(text.substr(x + 1));
  if (!w || !h) return std::nullopt;
  return WindowSize{*w, *h};
}

ClientOptions parseClientOptions(const std::vector<std::string>& args, const std::filesystem::path& settings) {
  po::options_description opts("kumite: a local match against the AI in a window");
  opts.add_options()("help,h", "show this help")("seed", po::value<unsigned long long>()->default_value(1)->value_name("S"),
                                                 "seed of the planners and the AI")(
      "distance", po::value<double>()->value_name("M"),
      "start distance between the fighters in metres, 0.4 to 3 (default: params.kv)")(
      "no-hud", "draw the scene without scores and text")("screenshot", po::value<std::string>()->value_name("PATH"),
                                                          "after --frames frames, write the window to PATH (PNG) and exit")(
      "frames", po::value<long long>()->value_name("N"),
      "step N frames as fast as the planners allow (deterministic) and exit; --screenshot is written at the end (default 0)")(
      "script", po::value<std::string>()->value_name("FILE"), "replay synthetic input from FILE (see src/client/script.h)")(
      "script-start", po::value<std::uint32_t>()->value_name("F"),
      "with --script: the script's frame F is this run's first (the menu hands its script on this way)")(
      "record", po::value<std::string>()->value_name("FILE"),
      "also save the match record to FILE (every match is kept in the replays folder anyway)")(
      "practice", po::value<std::string>()->value_name("KIND"),
      "practice against a sparring partner that only guards, only blocks or only punches (guard, block, punch); the scores "
      "show, nothing ends the round")("punch-every", po::value<double>()->value_name("S"),
                                      "with --practice punch: seconds of game time between its punches, 0.5 to 10 (default 2)")(
      "tutorial", "the tutorial: short steps that teach the controls, each done in the match before the next");
  addDataOption(opts);
  // The caption names the file generically: help2man turns this text into the man page.
  po::options_description saved(
      "settings (also read from $XDG_CONFIG_HOME/kumite/kumite.conf, usually ~/.config/kumite/kumite.conf; the command line "
      "wins)");
  addSettingOptions(saved, true);
  opts.add(saved);
  po::variables_map vm = parseArgs(args, opts);
  std::set<std::string> on_command_line;
  for (const auto& [name, value] : vm)
    if (!value.defaulted()) on_command_line.insert(name);

  // The settings file fills in what the command line left out (store() keeps values it has).
  // --help works even while the settings file is broken.
  if (!settings.empty() && !vm.count("help") && std::filesystem::exists(settings)) {
    std::ifstream in(settings);
    if (!in) throw UsageError("cannot read the settings file " + settings.string());
    po::options_description file_opts;
    addSettingOptions(file_opts, false);
    try {
      po::store(po::parse_config_file(in, file_opts), vm);
      po::notify(vm);
    } catch (const po::error& e) {
      throw UsageError(settings.string() + ": " + e.what());
    }
  }
  // A bad value names the option where it came from: the command line or the settings file.
  const auto bad = [&](const std::string& name, const std::string& problem) {
    return UsageError(on_command_line.contains(name) ? "--" + name + " " + problem
                                                     : settings.string() + ": " + name + " " + problem);
  };

  ClientOptions o;
  std::ostringstream help;
  help << opts;
  o.help_text = help.str();
  o.settings_file = settings;
  o.help = vm.count("help") > 0;
  if (vm.count("ai")) o.ai_level = vm["ai"].as<int>();
  if (o.ai_level < 1 || o.ai_level > 3) throw bad("ai", "must be 1, 2 or 3, got " + std::to_string(o.ai_level));
  o.seed = vm["seed"].as<unsigned long long>();
  if (vm.count("distance")) {
    o.distance = vm["distance"].as<double>();
    if (!(o.distance >= 0.4 && o.distance <= 3.0)) throw UsageError("--distance must be between 0.4 and 3.0 metres");
  }
  if (vm.count("speed")) o.speed = vm["speed"].as<double>();
  if (!(o.speed >= 0.12 - 1e-9 && o.speed <= 1.0 + 1e-9)) throw bad("speed", "must be between 0.12 and 1.0");
  if (vm.count("swap-buttons")) o.swap_buttons = vm["swap-buttons"].as<bool>();
  if (vm.count("palette")) {
    const auto palette = parsePaletteKind(vm["palette"].as<std::string>());
    if (!palette) throw bad("palette", "must be standard or colorblind, got '" + vm["palette"].as<std::string>() + "'");
    o.palette = *palette;
  }
  if (vm.count("size")) {
    const auto size = parseWindowSize(vm["size"].as<std::string>());
    if (!size)
      throw bad("size", "must be WxH with both between 320 and 7680, e.g. 1280x720; got '" + vm["size"].as<std::string>() + "'");
    o.size = *size;
  }
  if (vm.count("fullscreen")) o.fullscreen = vm["fullscreen"].as<bool>();
  if (vm.count("volume")) o.volume = vm["volume"].as<int>();
  if (o.volume < 0 || o.volume > 100) throw bad("volume", "must be 0 to 100, got " + std::to_string(o.volume));
  if (vm.count("mute")) o.mute = vm["mute"].as<bool>();
  if (vm.count("recent-hosts")) {
    std::istringstream hosts(vm["recent-hosts"].as<std::string>());
    for (std::string h; hosts >> h;) o.recent_hosts.push_back(h);
  }
  for (const KeyAction& a : keyActions()) {
    const std::string name = "keys." + a.name;
    if (!vm.count(name)) continue;
    try {
      o.keys.bind(a.name, vm[name].as<std::string>());
    } catch (const std::invalid_argument& e) {
      throw bad(name, std::string("is not a key: ") + e.what());
    }
  }
  if (const std::string c = o.keys.conflict(); !c.empty())
    throw UsageError("key bindings: " + c + (settings.empty() ? "" : " (see " + settings.string() + ")"));
  o.hud = vm.count("no-hud") == 0;
  if (vm.count("screenshot")) {
    o.screenshot = vm["screenshot"].as<std::string>();
    if (o.screenshot.empty()) throw UsageError("--screenshot needs a file name");
  }
  if (vm.count("frames")) {
    o.frames = vm["frames"].as<long long>();
    if (*o.frames < 0 || *o.frames > 1'000'000) throw UsageError("--frames must be between 0 and 1000000");
  } else if (!o.screenshot.empty()) {
    o.frames = 0;
  }
  if (vm.count("script")) o.script = vm["script"].as<std::string>();
  if (vm.count("script-start")) o.script_start = vm["script-start"].as<std::uint32_t>();
  if (vm.count("record")) {
    o.record = vm["record"].as<std::string>();
    if (o.record.empty()) throw UsageError("--record needs a file name");
  }
  if (vm.count("replay-hits")) o.replay_hits = vm["replay-hits"].as<bool>();
  if (vm.count("practice")) {
    const auto kind = sparringKindOf(vm["practice"].as<std::string>());
    if (!kind) throw UsageError("--practice must be guard, block or punch, got '" + vm["practice"].as<std::string>() + "'");
    o.practice = SparringOptions{*kind, 60};
  }
  if (vm.count("punch-every")) {
    const double s = vm["punch-every"].as<double>();
    if (!o.practice || o.practice->kind != SparringKind::Punch) throw UsageError("--punch-every goes with --practice punch");
    if (!(s >= 0.5 && s <= 10)) throw UsageError("--punch-every must be between 0.5 and 10 seconds");
    o.punch_every = s;
  }
  o.tutorial = vm.count("tutorial") > 0;
  if (o.tutorial && o.practice) throw UsageError("--tutorial and --practice are two modes: choose one");
  if ((o.practice || o.tutorial) && !o.record.empty())
    throw UsageError(std::string("--record does not go with --") + (o.tutorial ? "tutorial" : "practice") +
                     ": nothing is recorded there");
  if (vm.count("data")) o.data = vm["data"].as<std::string>();
  return o;
}

}  // namespace kumite::client
