// The --script parser: what each line means, and clear errors for bad lines.

#include "client/script.h"

#include <catch2/catch.hpp>

using namespace kumite::client;

namespace {

std::string errorOf(const std::string& text) {
  try {
    parseScript(text, "s.txt");
  } catch (const ScriptError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("script lines parse into commands, sorted by frame, file order kept within one", "[script]") {
  const auto cmds = parseScript(
      "# a comment\n"
      "frame 5 click right head\n"
      "frame 8 key W down   # trailing comment\n"
      "\n"
      "frame 9 drag left 0.1 0 0.05\n"
      "frame 2 click left 100 200 shift\n"
      "frame 5 report\n"
      "frame 7 press esc\n"
      "frame 7 click left own right\n"
      "frame 7 click right hand left\n"
      "frame 10 screenshot out/a.png\n"
      "frame 11 wheel -2\n"
      "frame 12 quit\n",
      "s.txt");
  REQUIRE(cmds.size() == 11);
  CHECK(cmds[0].frame == 2);
  CHECK(cmds[0].kind == ScriptCommand::Kind::Click);
  CHECK(cmds[0].target == ClickTarget::Pixel);
  CHECK(cmds[0].x == 100);
  CHECK(cmds[0].y == 200);
  CHECK(cmds[0].shift);
  CHECK(cmds[0].line == 6);
  CHECK(cmds[1].frame == 5);
  CHECK(cmds[1].button == sf::Mouse::Right);
  CHECK(cmds[1].target == ClickTarget::Head);
  CHECK_FALSE(cmds[1].shift);
  CHECK(cmds[2].kind == ScriptCommand::Kind::Report);  // same frame: file order
  CHECK(cmds[3].kind == ScriptCommand::Kind::Key);
  CHECK(cmds[3].key == sf::Keyboard::Escape);
  CHECK(cmds[3].press);
  CHECK(cmds[4].target == ClickTarget::OwnHand);
  CHECK(cmds[4].hand == 1);
  CHECK(cmds[5].target == ClickTarget::OpponentHand);
  CHECK(cmds[5].hand == 0);
  CHECK(cmds[6].key == sf::Keyboard::W);
  CHECK(cmds[6].down);
  CHECK_FALSE(cmds[6].press);
  CHECK(cmds[7].kind == ScriptCommand::Kind::Drag);
  CHECK(cmds[7].hand == 0);
  CHECK(cmds[7].offset.isApprox(Eigen::Vector3d(0.1, 0, 0.05)));
  CHECK(cmds[8].path == "out/a.png");
  CHECK(cmds[9].wheel == -2);
  CHECK(cmds[10].kind == ScriptCommand::Kind::Quit);
}

TEST_CASE("key names", "[script]") {
  const auto k = [](const std::string& name) { return parseScript("frame 0 press " + name, "k")[0].key; };
  CHECK(k("a") == sf::Keyboard::A);
  CHECK(k("3") == sf::Keyboard::Num3);
  CHECK(k("F3") == sf::Keyboard::F3);
  CHECK(k("Space") == sf::Keyboard::Space);
  CHECK(k("+") == sf::Keyboard::Add);
  CHECK(k("minus") == sf::Keyboard::Subtract);
  CHECK(k("Up") == sf::Keyboard::Up);
}

TEST_CASE("bad script lines are refused with the file, the line and the problem", "[script]") {
  CHECK(errorOf("frame 1 report\nframe x click left head\n") == "s.txt:2: the frame must be a whole number, got 'x'");
  CHECK(errorOf("click left head") == "s.txt:1: a line starts with 'frame N', got 'click'");
  CHECK(errorOf("frame 3") == "s.txt:1: missing a command");
  CHECK(errorOf("frame 3 punch left head") ==
        "s.txt:1: expected a command (click, drag, key, press, wheel, report, screenshot, wait, quit), got 'punch'");
  CHECK(errorOf("frame 3 wait joiner") == "s.txt:1: expected what to wait for (invite), got 'joiner'");
  CHECK(errorOf("frame 3 click middle head") == "s.txt:1: expected the mouse button (left, right), got 'middle'");
  CHECK(errorOf("frame 3 click left knee") == "s.txt:1: expected what to click (head, chest, hand, own), got 'knee'");
  CHECK(errorOf("frame 3 click left 10") == "s.txt:1: missing Y");
  CHECK(errorOf("frame 3 click left head now") == "s.txt:1: expected 'shift' or the end of the line (shift), got 'now'");
  CHECK(errorOf("frame 3 drag left 0.1 0") == "s.txt:1: missing DZ");
  CHECK(errorOf("frame 3 drag left 0.1 zero 0") == "s.txt:1: DY must be a number, got 'zero'");
  CHECK(errorOf("frame 3 drag left 5 0 0") == "s.txt:1: a drag of more than 2 m cannot be meant");
  CHECK(errorOf("frame 3 key W") == "s.txt:1: missing 'down' or 'up'");
  CHECK(errorOf("frame 3 key Banana down") == "s.txt:1: unknown key 'Banana'");
  CHECK(errorOf("frame 3 report now") == "s.txt:1: unexpected 'now' at the end of the line");
  CHECK(errorOf("frame -1 report") == "s.txt:1: the frame must be between 0 and 100000000, got -1");
  CHECK(errorOf("frame 3 screenshot") == "s.txt:1: missing a file name");
}

TEST_CASE("a missing script file is an error naming it", "[script]") {
  CHECK_THROWS_WITH(loadScript("/nonexistent/kumite.script"), "/nonexistent/kumite.script: cannot read the script");
}

TEST_CASE("wait parses, and a script handed on from the menu starts at its frame", "[script]") {
  const auto all = parseScript("frame 0 wait invite\nframe 2 report\nframe 5 quit\nframe 1 press W\n", "s.txt");
  REQUIRE(all.size() == 4);
  CHECK(all[0].kind == ScriptCommand::Kind::Wait);
  CHECK(all[0].path == "invite");
  const auto rest = scriptFrom(all, 2);
  REQUIRE(rest.size() == 2);
  CHECK((rest[0].kind == ScriptCommand::Kind::Report && rest[0].frame == 0));
  CHECK((rest[1].kind == ScriptCommand::Kind::Quit && rest[1].frame == 3));
  CHECK(scriptFrom(all, 0).size() == 4);
}
