// The main menu's logic: every mode is reached with keys and with clicks, and what it
// chooses is the command line of that mode.

#include "client/menu.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace kumite::client;
using Key = sf::Keyboard;
using Args = std::vector<std::string>;

namespace {

int indexOf(const Menu& m, const std::string& label) {
  const auto e = m.entries();
  for (std::size_t i = 0; i < e.size(); ++i)
    if (e[i].label == label) return static_cast<int>(i);
  return -1;
}

}  // namespace

TEST_CASE("the menu plays against the AI at the level set with Left and Right", "[menu]") {
  ClientOptions o;
  Menu m(o);
  CHECK(m.title() == "KUMITE");
  CHECK(m.entries().front().value == "level 2");
  m.key(Key::Right);
  m.key(Key::Right);  // clamped at 3
  CHECK(m.entries().front().value == "level 3");
  m.key(Key::Enter);
  REQUIRE(m.done());
  CHECK(m.choice() == Args{"--ai", "3"});
}

TEST_CASE("the menu hosts on the port typed, and refuses an empty port", "[menu]") {
  Menu m{ClientOptions{}};
  const int host = indexOf(m, "Host a match");
  m.select(host);
  CHECK(m.entries()[static_cast<std::size_t>(host)].value == "port 7777");
  for (int i = 0; i < 4; ++i) m.key(Key::Backspace);
  m.key(Key::Enter);
  CHECK_FALSE(m.done());
  m.type("9100");
  m.key(Key::Left);
  m.key(Key::Enter);
  REQUIRE(m.done());
  CHECK(m.choice() == Args{"host", "--port", "9099"});
}

TEST_CASE("the menu joins a typed address or a recent one, and remembers it first", "[menu]") {
  ClientOptions o;
  o.recent_hosts = {"alpha:7000", "beta"};
  Menu m(o);
  m.activate(indexOf(m, "Join a match"));
  REQUIRE(m.page() == Menu::Page::Join);
  CHECK(m.entries()[1].label == "alpha:7000");
  m.type("gamma.example:8000 !");  // a space and '!' are no part of an address
  CHECK(m.address() == "gamma.example:8000");
  m.key(Key::Enter);
  REQUIRE(m.done());
  CHECK(m.choice() == Args{"join", "gamma.example:8000"});
  CHECK(m.recentHosts() == Args{"gamma.example:8000", "alpha:7000", "beta"});

  Menu r(o);
  r.activate(indexOf(r, "Join a match"));
  r.key(Key::Down);
  r.key(Key::Down);
  r.key(Key::Enter);
  CHECK(r.choice() == Args{"join", "beta"});
  CHECK(r.recentHosts() == Args{"beta", "alpha:7000"});
  bool saved = false;
  for (const auto& [name, value] : r.settingChanges()) saved |= name == "recent-hosts" && value == "beta alpha:7000";
  CHECK(saved);

  Menu back(o);
  back.activate(indexOf(back, "Join a match"));
  back.activate(static_cast<int>(back.entries().size()) - 1);  // Back
  CHECK(back.page() == Menu::Page::Main);
  back.key(Key::Escape);
  CHECK(back.done());
  CHECK_FALSE(back.choice());  // Esc on the main page quits
}

TEST_CASE("the settings page changes every setting and reports only the changes", "[menu]") {
  ClientOptions o;
  Menu m(o);
  m.activate(indexOf(m, "Settings"));
  REQUIRE(m.page() == Menu::Page::Settings);
  CHECK(m.settingChanges().empty());
  m.key(Key::Right);  // speed 0.2 -> 0.35
  m.key(Key::Down);
  m.key(Key::Left);  // AI 2 -> 1
  m.key(Key::Down);
  m.key(Key::Enter);  // palette
  m.key(Key::Down);
  m.key(Key::Right);  // swap
  m.key(Key::Down);
  m.key(Key::Left);  // volume 90
  m.key(Key::Down);
  m.key(Key::Right);  // fullscreen
  m.key(Key::Down);
  m.key(Key::Right);  // the instant replay after each scoring hit
  m.key(Key::Down);
  m.key(Key::Enter);  // Back
  CHECK(m.page() == Menu::Page::Main);
  CHECK(m.entries()[static_cast<std::size_t>(m.selected())].label == "Settings");
  const std::vector<std::pair<std::string, std::string>> want = {{"speed", "0.35"},         {"ai", "1"},
                                                                 {"palette", "colorblind"}, {"swap-buttons", "true"},
                                                                 {"volume", "90"},          {"fullscreen", "true"},
                                                                 {"replay-hits", "true"}};
  CHECK(m.settingChanges() == want);
  CHECK(m.entries().front().value == "level 1");  // the new AI level is the one played
}

TEST_CASE("modes other parts add are listed and chosen; Quit quits", "[menu]") {
  Menu m(ClientOptions{}, {{"Tournament", {"tournament", "host:1"}}});
  const int extra = indexOf(m, "Tournament");
  CHECK(extra == indexOf(m, "Replays") + 1);
  m.activate(extra);
  CHECK(m.choice() == Args{"tournament", "host:1"});
  Menu q{ClientOptions{}};
  q.key(Key::Up);  // wraps to the last entry
  CHECK(q.entries()[static_cast<std::size_t>(q.selected())].label == "Quit");
  q.key(Key::Enter);
  CHECK(q.done());
  CHECK_FALSE(q.choice());
  q.select(99);  // out of range: nothing
  CHECK(q.selected() == static_cast<int>(q.entries().size()) - 1);
}

TEST_CASE("kumite opens the menu only when no mode is named", "[menu]") {
  CHECK(menuFirst({}));
  CHECK(menuFirst({"--size", "800x600", "--mute", "--script", "x.txt"}));
  CHECK_FALSE(menuFirst({"--ai", "2"}));
  CHECK_FALSE(menuFirst({"--frames=3"}));
  CHECK_FALSE(menuFirst({"--headless"}));
  CHECK_FALSE(menuFirst({"--speed", "1"}));
}

TEST_CASE("the menu after a command-line match keeps the window's options and drops the mode's", "[menu]") {
  CHECK(windowArgs({"--ai", "2", "--mute", "--frames=400", "--size", "800x600", "--tutorial", "--script", "s.txt",
                    "--script-start", "9"}) == Args{"--mute", "--size", "800x600", "--script", "s.txt"});
  CHECK(windowArgs({"--practice", "punch", "--punch-every", "2", "--seed=3", "--data", "d", "--screenshot", "x.png", "--record",
                    "r.kmr"}) == Args{"--data", "d"});
  CHECK(windowArgs({"--script-start=4", "--palette", "colorblind"}) == Args{"--palette", "colorblind"});
  CHECK(menuFirst(windowArgs({"--ai", "3", "--distance", "0.7", "--speed", "1", "--mute"})));
}

TEST_CASE("the main page lists every mode", "[menu]") {
  Menu m{ClientOptions{}};
  for (const char* label : {"Play against the AI", "Practice", "Tutorial", "Host a match", "Join a match", "Watch a match",
                            "Replays", "Settings", "Quit"})
    CHECK(indexOf(m, label) >= 0);
}

TEST_CASE("Practice chooses the sparring partner with Left and Right", "[menu]") {
  Menu m{ClientOptions{}};
  const int practice = indexOf(m, "Practice");
  m.select(practice);
  CHECK(m.entries()[static_cast<std::size_t>(practice)].value == "partner guards");
  m.key(Key::Right);
  CHECK(m.entries()[static_cast<std::size_t>(practice)].value == "partner blocks");
  m.key(Key::Right);
  m.key(Key::Right);
  CHECK(m.entries()[static_cast<std::size_t>(practice)].value == "partner punches every 2 s");
  m.key(Key::Enter);
  REQUIRE(m.done());
  CHECK(m.choice() == Args{"--practice", "punch", "--punch-every", "2"});
  Menu g{ClientOptions{}};
  g.select(indexOf(g, "Practice"));
  g.key(Key::Left);  // wraps to the last partner
  g.key(Key::Left);
  g.key(Key::Left);
  g.key(Key::Left);
  g.activate(indexOf(g, "Practice"));
  CHECK(g.choice() == Args{"--practice", "block"});
  Menu t{ClientOptions{}};
  t.activate(indexOf(t, "Tutorial"));
  CHECK(t.choice() == Args{"--tutorial"});
}

TEST_CASE("Watch a match spectates a typed address or URL, or a recent host", "[menu]") {
  ClientOptions o;
  o.recent_hosts = {"alpha:7000"};
  Menu m(o);
  m.activate(indexOf(m, "Watch a match"));
  REQUIRE(m.page() == Menu::Page::Spectate);
  CHECK(m.title() == "WATCH A MATCH");
  m.type("redis://127.0.0.1:6379/kumite");
  CHECK(m.address() == "redis://127.0.0.1:6379/kumite");
  m.key(Key::Enter);
  REQUIRE(m.done());
  CHECK(m.choice() == Args{"spectate", "redis://127.0.0.1:6379/kumite"});
  Menu r(o);
  r.activate(indexOf(r, "Watch a match"));
  r.activate(1);
  CHECK(r.choice() == Args{"spectate", "alpha:7000"});
  Menu back(o);
  back.activate(indexOf(back, "Watch a match"));
  back.key(Key::Escape);
  CHECK(back.page() == Menu::Page::Main);
  CHECK_FALSE(back.done());
}

TEST_CASE("Replays lists the records and plays the one chosen", "[menu]") {
  const std::vector<std::filesystem::path> records{"/r/20261215-120000-a-vs-b.kmr", "/r/saved/final.kmr"};
  Menu m(ClientOptions{}, {}, records);
  const int replays = indexOf(m, "Replays");
  CHECK(m.entries()[static_cast<std::size_t>(replays)].value == "2 records");
  m.activate(replays);
  REQUIRE(m.page() == Menu::Page::Replays);
  REQUIRE(m.entries().size() == 3);
  CHECK(m.entries()[0].label == "20261215-120000-a-vs-b");
  CHECK(m.entries()[1].label == "final");
  CHECK(m.entries()[1].value == "saved");
  m.key(Key::Down);
  m.key(Key::Enter);
  REQUIRE(m.done());
  CHECK(m.choice() == Args{"replay", "/r/saved/final.kmr"});
  Menu back(ClientOptions{}, {}, records);
  back.activate(indexOf(back, "Replays"));
  back.activate(2);  // Back
  CHECK(back.page() == Menu::Page::Main);
  CHECK(back.selected() == indexOf(back, "Replays"));
}

TEST_CASE("the replay list takes the kept and the saved records, newest first", "[menu]") {
  const auto dir = std::filesystem::temp_directory_path() / ("kumite-menu-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "saved");
  const auto touch = [](const std::filesystem::path& p, int age_s) {
    std::ofstream(p) << "x";
    std::filesystem::last_write_time(p, std::filesystem::file_time_type::clock::now() - std::chrono::seconds(age_s));
  };
  touch(dir / "20261215-100000-a-vs-b.kmr", 300);
  touch(dir / "20261215-110000-a-vs-b.kmr", 200);
  touch(dir / "saved" / "best.kmr", 100);
  touch(dir / "notes.txt", 0);  // not a record
  const auto list = replayList(dir);
  REQUIRE(list.size() == 3);
  CHECK(list[0].filename() == "best.kmr");
  CHECK(list[1].filename() == "20261215-110000-a-vs-b.kmr");
  CHECK(replayList(dir, 1).size() == 1);
  CHECK(replayList(dir / "none").empty());
  std::filesystem::remove_all(dir);
}
