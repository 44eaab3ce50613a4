// The client's command line.

#include <catch2/catch.hpp>

#include "client/client_options.h"
#include "kumite/command_line.h"

using namespace kumite::client;
using kumite::UsageError;

namespace {

ClientOptions parse(const std::vector<std::string>& args) { return parseClientOptions(args); }

std::string errorOf(const std::vector<std::string>& args) {
  try {
    parseClientOptions(args);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("defaults follow the paper: 0.2x speed, AI level 2, no screenshot", "[options]") {
  const ClientOptions o = parse({});
  CHECK(o.speed == 0.2);
  CHECK(o.ai_level == 2);
  CHECK(o.size.width == 1280);
  CHECK(o.size.height == 720);
  CHECK_FALSE(o.swap_buttons);
  CHECK(o.palette == PaletteKind::Standard);
  CHECK_FALSE(o.frames);
  CHECK(o.screenshot.empty());
  CHECK(o.hud);
  CHECK(o.help_text.find("--swap-buttons") != std::string::npos);
}

TEST_CASE("every option is read", "[options]") {
  const ClientOptions o =
      parse({"--ai",           "3",         "--seed",     "9",      "--distance", "1.4",    "--speed",  "0.12",
             "--swap-buttons", "--palette", "colorblind", "--size", "800x600",    "--mute", "--no-hud", "--screenshot",
             "a.png",          "--script",  "s.txt",      "--data", "/tmp/d"});
  CHECK(o.ai_level == 3);
  CHECK(o.seed == 9);
  CHECK(o.distance == 1.4);
  CHECK(o.speed == 0.12);
  CHECK(o.swap_buttons);
  CHECK(o.palette == PaletteKind::Colorblind);
  CHECK(o.size.width == 800);
  CHECK(o.size.height == 600);
  CHECK(o.mute);
  CHECK_FALSE(o.hud);
  CHECK(o.screenshot == "a.png");
  CHECK(o.frames == 0);  // a screenshot alone shows the start
  CHECK(o.script == "s.txt");
  CHECK(o.data == "/tmp/d");
  CHECK(parse({"--frames", "12"}).frames == 12);
}

TEST_CASE("bad options are refused with the option named", "[options]") {
  CHECK(errorOf({"--frobnicate"}).find("unrecognised option '--frobnicate'") != std::string::npos);
  CHECK(errorOf({"--ai", "4"}) == "--ai must be 1, 2 or 3, got 4");
  CHECK(errorOf({"--speed", "0.1"}) == "--speed must be between 0.12 and 1.0");
  CHECK(errorOf({"--speed", "2"}) == "--speed must be between 0.12 and 1.0");
  CHECK(errorOf({"--distance", "9"}) == "--distance must be between 0.4 and 3.0 metres");
  CHECK(errorOf({"--palette", "sepia"}) == "--palette must be standard or colorblind, got 'sepia'");
  CHECK(errorOf({"--size", "100x100"}).find("--size must be WxH") == 0);
  CHECK(errorOf({"--frames", "-3"}) == "--frames must be between 0 and 1000000");
  CHECK(errorOf({"--frames", "lots"}).find("invalid") != std::string::npos);
}

TEST_CASE("window sizes", "[options]") {
  CHECK(parseWindowSize("1920x1080")->width == 1920);
  CHECK(parseWindowSize("1920x1080")->height == 1080);
  CHECK_FALSE(parseWindowSize("1920"));
  CHECK_FALSE(parseWindowSize("x1080"));
  CHECK_FALSE(parseWindowSize("1920x"));
  CHECK_FALSE(parseWindowSize("19a0x1080"));
  CHECK_FALSE(parseWindowSize("-640x480"));
  CHECK_FALSE(parseWindowSize("99999x480"));
}
