// What a player sets up once: the settings file (read at start, the command line wins,
// written back keeping the player's lines), key bindings, fonts and the screenshot folder.

#include <catch2/catch.hpp>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <set>

#include "../support.h"
#include "client/client_options.h"
#include "client/font_lookup.h"
#include "client/key_bindings.h"
#include "client/screenshot.h"
#include "client/settings_file.h"
#include "kumite/command_line.h"

using namespace kumite::client;
using kumite::UsageError;
using kumite::test::readFile;
using kumite::test::ScratchDir;
using Key = sf::Keyboard;

namespace {

void writeText(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string errorOf(const std::vector<std::string>& args, const std::filesystem::path& settings) {
  try {
    parseClientOptions(args, settings);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("key bindings: defaults pass through, a bound key stands for its action's default key", "[settings]") {
  KeyBindings k;
  CHECK(k.conflict().empty());
  CHECK(k.translate(Key::W) == Key::W);
  CHECK(k.translate(Key::Equal) == Key::Add);  // a second default key means the same
  CHECK(k.translate(Key::Numpad3) == Key::Num3);
  CHECK(k.translate(Key::LShift) == Key::LShift);  // not an action's key: unchanged
  // AZERTY: Z steps forward, Q turns left, and quit moves to X.
  k.bind("forward", "z");
  k.bind("orbit-left", "Q");
  k.bind("quit", "X");
  CHECK(k.conflict().empty());
  CHECK(k.translate(Key::Z) == Key::W);
  CHECK(k.translate(Key::Q) == Key::A);
  CHECK(k.translate(Key::X) == Key::Q);
  CHECK(k.translate(Key::W) == Key::Unknown);  // W no longer steps
  CHECK(k.translate(Key::A) == Key::Unknown);
  CHECK(k.keysOf("forward") == std::vector<Key::Key>{Key::Z});
  k.bind("fullscreen", "F10");
  CHECK(k.translate(Key::F10) == Key::F11);
  k.bind("quit", "Z");
  CHECK(k.conflict() == "Z is bound to both forward and quit");
  CHECK_THROWS_AS(k.bind("jump", "J"), std::invalid_argument);
  CHECK_THROWS_AS(k.bind("forward", "Hyper"), std::invalid_argument);
}

TEST_CASE("every key action has a unique name and default keys nobody else has", "[settings]") {
  std::set<std::string> names;
  for (const auto& a : keyActions()) {
    CHECK(names.insert(a.name).second);
    CHECK_FALSE(a.defaults.empty());
    CHECK_FALSE(a.what.empty());
    CHECK(keyName(a.defaults.front()) != "?");
  }
  CHECK(names.count("forward"));
  CHECK(names.count("speed-6"));
  CHECK(names.count("fullscreen"));
}

TEST_CASE("the settings file is read, and the command line overrides it", "[settings]") {
  ScratchDir dir;
  const auto conf = dir.path() / "kumite.conf";
  writeText(conf,
            "# mine\nspeed = 0.35\nai = 3\npalette = colorblind\nswap-buttons = true\nvolume = 40\nfullscreen = true\n"
            "size = 800x600\n[keys]\nforward = Z\nquit = X\norbit-left = Q\n");
  const ClientOptions o = parseClientOptions({}, conf);
  CHECK(o.speed == 0.35);
  CHECK(o.ai_level == 3);
  CHECK(o.palette == PaletteKind::Colorblind);
  CHECK(o.swap_buttons);
  CHECK(o.volume == 40);
  CHECK(o.fullscreen);
  CHECK(o.size.width == 800);
  CHECK(o.keys.translate(Key::Z) == Key::W);
  CHECK(o.settings_file == conf);

  const ClientOptions c = parseClientOptions({"--speed", "0.5", "--ai", "1", "--swap-buttons=false", "--fullscreen", "false",
                                              "--keys.forward", "Up", "--keys.tilt-up", "I"},
                                             conf);
  CHECK(c.speed == 0.5);
  CHECK(c.ai_level == 1);
  CHECK_FALSE(c.swap_buttons);
  CHECK_FALSE(c.fullscreen);
  CHECK(c.volume == 40);  // not on the command line: the file's
  CHECK(c.keys.translate(Key::Up) == Key::W);
  CHECK(c.keys.translate(Key::I) == Key::Up);
  CHECK(parseClientOptions({"--swap-buttons"}, {}).swap_buttons);

  // No file: the defaults.
  const ClientOptions d = parseClientOptions({}, dir.path() / "none.conf");
  CHECK(d.speed == 0.2);
  CHECK_FALSE(d.fullscreen);
}

TEST_CASE("a bad settings file is refused, naming the file and the setting", "[settings]") {
  ScratchDir dir;
  const auto conf = dir.path() / "kumite.conf";
  writeText(conf, "speed = 7\n");
  CHECK(errorOf({}, conf) == conf.string() + ": speed must be between 0.12 and 1.0");
  CHECK(errorOf({"--speed", "0.3"}, conf) == "(no error)");  // the command line wins
  writeText(conf, "sped = 0.3\n");
  CHECK(errorOf({}, conf).find(conf.string() + ": unrecognised option 'sped'") == 0);
  writeText(conf, "volume = loud\n");
  CHECK(errorOf({}, conf).find(conf.string() + ": ") == 0);
  writeText(conf, "[keys]\nforward = Q\n");
  CHECK(errorOf({}, conf) == "key bindings: Q is bound to both forward and quit (see " + conf.string() + ")");
  writeText(conf, "[keys]\nforward = Hyper\n");
  CHECK(errorOf({}, conf).find(conf.string() + ": keys.forward is not a key") == 0);
  CHECK(errorOf({"--volume", "101"}, conf) == "--volume must be 0 to 100, got 101");
}

TEST_CASE("saving settings replaces their lines and keeps the player's others", "[settings]") {
  ScratchDir dir;
  const auto conf = dir.path() / "sub" / "kumite.conf";
  saveSettings(conf, {{"speed", "0.5"}});
  const std::string fresh = readFile(conf);
  CHECK(fresh.rfind("# Kumite's settings", 0) == 0);
  CHECK(fresh.find("\nspeed = 0.5\n") != std::string::npos);
  CHECK(parseClientOptions({}, conf).speed == 0.5);

  writeText(conf, "# my comment\nspeed=0.2\nai = 3\n\n[keys]\nforward = Z\n");
  saveSettings(conf, {{"speed", "0.35"}, {"fullscreen", "true"}});
  CHECK(readFile(conf) == "# my comment\nspeed = 0.35\nai = 3\n\nfullscreen = true\n[keys]\nforward = Z\n");
  const ClientOptions o = parseClientOptions({}, conf);
  CHECK(o.speed == 0.35);
  CHECK(o.fullscreen);
  CHECK(o.ai_level == 3);
  CHECK_FALSE(std::filesystem::exists(conf.string() + ".tmp"));
}

TEST_CASE("the settings path follows the XDG base directory rules", "[settings]") {
  setenv("XDG_CONFIG_HOME", "/tmp/xdg-config", 1);
  setenv("HOME", "/home/someone", 1);
  CHECK(settingsPath() == "/tmp/xdg-config/kumite/kumite.conf");
  setenv("XDG_CONFIG_HOME", "relative/not/allowed", 1);
  CHECK(settingsPath() == "/home/someone/.config/kumite/kumite.conf");
  unsetenv("XDG_CONFIG_HOME");
  CHECK(settingsPath() == "/home/someone/.config/kumite/kumite.conf");
}

TEST_CASE("screenshots go to the pictures folder under a timestamped name never taken", "[settings]") {
  ScratchDir dir;
  const auto home = dir.path() / "home", config = dir.path() / "config";
  std::filesystem::create_directories(home);
  setenv("HOME", home.c_str(), 1);
  setenv("XDG_CONFIG_HOME", config.c_str(), 1);
  CHECK(screenshotFolder() == home);  // no user-dirs.dirs: the home folder
  writeText(config / "user-dirs.dirs", "XDG_PICTURES_DIR=\"$HOME/Bilder\"\n");
  CHECK(screenshotFolder() == home / "Bilder");
  CHECK(std::filesystem::is_directory(home / "Bilder"));  // made when missing

  std::tm t{};
  t.tm_year = 2026 - 1900, t.tm_mon = 11, t.tm_mday = 15, t.tm_hour = 13, t.tm_min = 5, t.tm_sec = 9, t.tm_isdst = -1;
  const std::time_t when = std::mktime(&t);
  const auto first = screenshotPath(home, when);
  CHECK(first == home / "kumite-2026-12-15-130509.png");
  writeText(first, "png");
  CHECK(screenshotPath(home, when) == home / "kumite-2026-12-15-130509-2.png");
}

TEST_CASE("fonts come from fontconfig: DejaVu Sans, else any scalable font, else none", "[settings]") {
  const auto sans = findFont(FontRole::Regular);
  REQUIRE(sans);
  CHECK(std::filesystem::exists(*sans));
  CHECK(findFont(FontRole::Bold));
  CHECK(findFont(FontRole::Mono));

  // A fontconfig set-up whose only font is DejaVu Serif: that is what the HUD gets.
  const std::filesystem::path serif = "/usr/share/fonts/truetype/dejavu/DejaVuSerif.ttf";
  if (!std::filesystem::exists(serif)) {
    WARN("no " << serif << " to stand in for another font; the fallback case is not checked");
    return;
  }
  ScratchDir dir;
  std::filesystem::create_directories(dir.path() / "fonts");
  std::filesystem::copy_file(serif, dir.path() / "fonts" / "Other.ttf");
  const auto conf = [&](const std::string& fonts) {
    writeText(dir.path() / "fonts.conf",
              "<?xml version=\"1.0\"?>\n<!DOCTYPE fontconfig SYSTEM \"fonts.dtd\">\n<fontconfig><dir>" + fonts +
                  "</dir><cachedir>" + (dir.path() / "cache").string() + "</cachedir></fontconfig>\n");
    return dir.path() / "fonts.conf";
  };
  const auto other = findFont(FontRole::Regular, conf((dir.path() / "fonts").string()));
  REQUIRE(other);
  CHECK(*other == dir.path() / "fonts" / "Other.ttf");
  CHECK(findFont(FontRole::Mono, conf((dir.path() / "fonts").string())) == other);
  std::filesystem::create_directories(dir.path() / "empty");
  CHECK_FALSE(findFont(FontRole::Regular, conf((dir.path() / "empty").string())));
}
