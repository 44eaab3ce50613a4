#include "client/client_options.h"

#include <sstream>

#include "app/cli.h"

namespace po = boost::program_options;

namespace kumite::client {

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

ClientOptions parseClientOptions(const std::vector<std::string>& args) {
  po::options_description opts("kumite: a local match against the AI in a window");
  opts.add_options()("help,h", "show this help")("ai", po::value<int>()->default_value(2)->value_name("LEVEL"),
                                                 "the AI's difficulty, 1 (easiest) to 3")(
      "seed", po::value<unsigned long long>()->default_value(1)->value_name("S"), "seed of the planners and the AI")(
      "distance", po::value<double>()->value_name("M"),
      "start distance between the fighters in metres, 0.4 to 3 (default: params.kv)")(
      "speed", po::value<double>()->default_value(0.2, "0.2")->value_name("X"),
      "game speed, 0.12 to 1.0 of real time (the paper's players liked 0.2 best; keys 1-6 change it)")(
      "swap-buttons", "left mouse button drives the right hand and the right button the left hand")(
      "palette", po::value<std::string>()->default_value("standard")->value_name("NAME"),
      "HUD colours: standard (green punch, red hit) or colorblind (Okabe-Ito: blue punch, orange hit)")(
      "size", po::value<std::string>()->default_value("1280x720")->value_name("WxH"), "window size in pixels")(
      "mute", "no sound (the audio device is never opened)")("no-hud", "draw the scene without scores and text")(
      "screenshot", po::value<std::string>()->value_name("PATH"),
      "after --frames frames, write the window to PATH (PNG) and exit")(
      "frames", po::value<long long>()->value_name("N"),
      "step N frames as fast as the planners allow (deterministic) and exit; --screenshot is written at the end (default 0)")(
      "script", po::value<std::string>()->value_name("FILE"), "replay synthetic input from FILE (see src/client/script.h)")(
      "record", po::value<std::string>()->value_name("FILE"),
      "also save the match record to FILE (every match is kept in the replays folder anyway)")(
      "replay-hits", "after each of your scoring hits, replay the last 3 s at normal speed (key I does it on demand)");
  app::addDataOption(opts);
  const auto vm = app::parseArgs(args, opts);

  ClientOptions o;
  std::ostringstream help;
  help << opts;
  o.help_text = help.str();
  o.help = vm.count("help") > 0;
  o.ai_level = vm["ai"].as<int>();
  if (o.ai_level < 1 || o.ai_level > 3) throw app::UsageError("--ai must be 1, 2 or 3, got " + std::to_string(o.ai_level));
  o.seed = vm["seed"].as<unsigned long long>();
  if (vm.count("distance")) {
    o.distance = vm["distance"].as<double>();
    if (!(o.distance >= 0.4 && o.distance <= 3.0)) throw app::UsageError("--distance must be between 0.4 and 3.0 metres");
  }
  o.speed = vm["speed"].as<double>();
  if (!(o.speed >= 0.12 - 1e-9 && o.speed <= 1.0 + 1e-9)) throw app::UsageError("--speed must be between 0.12 and 1.0");
  o.swap_buttons = vm.count("swap-buttons") > 0;
  const auto palette = parsePaletteKind(vm["palette"].as<std::string>());
  if (!palette) throw app::UsageError("--palette must be standard or colorblind, got '" + vm["palette"].as<std::string>() + "'");
  o.palette = *palette;
  const auto size = parseWindowSize(vm["size"].as<std::string>());
  if (!size)
    throw app::UsageError("--size must be WxH with both between 320 and 7680, e.g. 1280x720; got '" +
                          vm["size"].as<std::string>() + "'");
  o.size = *size;
  o.mute = vm.count("mute") > 0;
  o.hud = vm.count("no-hud") == 0;
  if (vm.count("screenshot")) {
    o.screenshot = vm["screenshot"].as<std::string>();
    if (o.screenshot.empty()) throw app::UsageError("--screenshot needs a file name");
  }
  if (vm.count("frames")) {
    o.frames = vm["frames"].as<long long>();
    if (*o.frames < 0 || *o.frames > 1'000'000) throw app::UsageError("--frames must be between 0 and 1000000");
  } else if (!o.screenshot.empty()) {
    o.frames = 0;
  }
  if (vm.count("script")) o.script = vm["script"].as<std::string>();
  if (vm.count("record")) {
    o.record = vm["record"].as<std::string>();
    if (o.record.empty()) throw app::UsageError("--record needs a file name");
  }
  o.replay_hits = vm.count("replay-hits") > 0;
  if (vm.count("data")) o.data = vm["data"].as<std::string>();
  return o;
}

}  // namespace kumite::client
