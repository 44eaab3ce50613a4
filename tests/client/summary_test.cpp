// The match summary's counting and buttons: every hit counted once (an instant replay's
// hits again are not), by fighter, target and hand; the chart's steps; the strongest hit;
// clicks and keys on the buttons; where Save puts a record.

#include <catch2/catch.hpp>

#include "client/match_summary.h"
#include "client/match_tally.h"

using namespace kumite;
using namespace kumite::client;

namespace {

Hit hit(int fighter, int hand, HitTarget target, int points, std::uint32_t frame, double speed = 3) {
  Hit h;
  h.fighter = fighter;
  h.hand = hand;
  h.target = target;
  h.points = points;
  h.frame = frame;
  h.speed = speed;
  return h;
}

}  // namespace

TEST_CASE("the tally counts each hit once by fighter, target and hand", "[summary]") {
  MatchTally t;
  CHECK(t.add(hit(0, 0, HitTarget::Head, 5, 10)));
  CHECK(t.add(hit(0, 1, HitTarget::Chest, 3, 20)));
  CHECK(t.add(hit(1, 1, HitTarget::Head, 7, 20, 6.5)));
  CHECK(t.add(hit(0, 0, HitTarget::Head, 4, 40)));
  // The instant replay shows frame 20 again: nothing is counted twice.
  CHECK_FALSE(t.add(hit(0, 1, HitTarget::Chest, 3, 20)));
  CHECK_FALSE(t.add(hit(1, 1, HitTarget::Head, 7, 20, 6.5)));
  CHECK(t.hits().size() == 4);
  CHECK(t.of(0, HitTarget::Head, 0).hits == 2);
  CHECK(t.of(0, HitTarget::Head, 0).points == 9);
  CHECK(t.of(0, HitTarget::Head, 1).hits == 0);
  CHECK(t.of(0, HitTarget::Chest, 1).points == 3);
  CHECK(t.of(1, HitTarget::Head, 1).points == 7);
  CHECK(t.points(0) == 12);
  CHECK(t.points(1) == 7);
  REQUIRE(t.strongest());
  CHECK(t.strongest()->fighter == 1);
  CHECK(t.strongest()->points == 7);
  t.reset();
  CHECK(t.hits().empty());
  CHECK_FALSE(t.strongest());
  CHECK(t.add(hit(0, 1, HitTarget::Chest, 3, 20)));  // a new match: counted again
}

TEST_CASE("the strongest hit is the one of most points, the faster among equals", "[summary]") {
  MatchTally t;
  t.add(hit(0, 0, HitTarget::Head, 6, 10, 4.0));
  t.add(hit(1, 0, HitTarget::Chest, 6, 12, 5.0));
  t.add(hit(0, 1, HitTarget::Head, 2, 14, 9.0));
  REQUIRE(t.strongest());
  CHECK(t.strongest()->frame == 12);
}

TEST_CASE("the chart's timeline steps at each hit and runs to the newest frame", "[summary]") {
  MatchTally t;
  t.reached(5);
  t.add(hit(0, 0, HitTarget::Head, 5, 10));
  t.add(hit(1, 0, HitTarget::Head, 2, 10));  // the same frame: one step
  t.add(hit(1, 1, HitTarget::Chest, 3, 30));
  t.reached(90);
  t.reached(60);  // never goes back (an instant replay shows older frames)
  const auto line = t.timeline();
  REQUIRE(line.size() == 4);
  CHECK((line[0].frame == 0 && line[0].first == 0 && line[0].second == 0));
  CHECK((line[1].frame == 10 && line[1].first == 5 && line[1].second == 2));
  CHECK((line[2].frame == 30 && line[2].first == 5 && line[2].second == 5));
  CHECK((line[3].frame == 90 && line[3].first == 5 && line[3].second == 5));
  CHECK(t.lastFrame() == 90);
}

TEST_CASE("the summary's buttons answer clicks and keys", "[summary]") {
  int saves = 0;
  SummaryHooks hooks;
  hooks.save = [&saves](const std::string& name) {
    ++saves;
    return std::filesystem::path("/x") / (name + ".kmr");
  };
  MatchSummary s(hooks);
  const Viewport v{960, 540};
  const auto buttons = s.buttons(v, 2);
  REQUIRE(buttons.size() == 5);  // rematch, save, menu, two hits
  CHECK(buttons[0].name == "rematch");
  CHECK(buttons[4].name == "hit2");
  SummaryAction a = SummaryAction::None;
  int index = -1;
  const auto click = [&](const SummaryButton& b) {
    return s.handle(InputEvent::mouse(InputKind::MouseDown, sf::Mouse::Left, int(b.x + b.w / 2), int(b.y + b.h / 2)), v, 2, a,
                    index);
  };
  CHECK(click(buttons[0]));
  CHECK(a == SummaryAction::Rematch);
  CHECK(click(buttons[4]));
  CHECK(a == SummaryAction::WatchHit);
  CHECK(index == 1);
  CHECK(click(buttons[2]));
  CHECK(a == SummaryAction::Menu);
  // A click beside every button is not the summary's.
  CHECK_FALSE(s.handle(InputEvent::mouse(InputKind::MouseDown, sf::Mouse::Left, 2, 2), v, 2, a, index));

  // Save: the first click opens the name field, typed keys edit it, Enter saves.
  CHECK(click(buttons[1]));
  CHECK(a == SummaryAction::None);
  CHECK(s.naming());
  for (int i = 0; i < 40; ++i) s.handle(InputEvent::keyEvent(InputKind::KeyDown, sf::Keyboard::Backspace), v, 2, a, index);
  CHECK(s.name().empty());
  for (auto k : {sf::Keyboard::B, sf::Keyboard::Num7, sf::Keyboard::Hyphen, sf::Keyboard::R})  // R types, it does not rematch
    s.handle(InputEvent::keyEvent(InputKind::KeyDown, k), v, 2, a, index);
  CHECK(s.name() == "b7-r");
  CHECK(a == SummaryAction::None);
  CHECK(s.handle(InputEvent::keyEvent(InputKind::KeyDown, sf::Keyboard::Enter), v, 2, a, index));
  REQUIRE(a == SummaryAction::Save);
  s.save();
  CHECK(saves == 1);
  CHECK_FALSE(s.naming());
  CHECK(s.message() == "saved to /x/b7-r.kmr");
  // Keys: R rematches, Q goes to the menu.
  CHECK(s.handle(InputEvent::keyEvent(InputKind::KeyDown, sf::Keyboard::R), v, 2, a, index));
  CHECK(a == SummaryAction::Rematch);
  CHECK(s.handle(InputEvent::keyEvent(InputKind::KeyDown, sf::Keyboard::Q), v, 2, a, index));
  CHECK(a == SummaryAction::Menu);
}

TEST_CASE("a summary without rematch or save offers only the menu", "[summary]") {
  SummaryHooks hooks;
  hooks.can_rematch = false;
  MatchSummary s(hooks);
  const auto buttons = s.buttons(Viewport{960, 540}, 0);
  REQUIRE(buttons.size() == 1);
  CHECK(buttons[0].name == "menu");
  SummaryAction a = SummaryAction::None;
  int index = 0;
  CHECK_FALSE(s.handle(InputEvent::keyEvent(InputKind::KeyDown, sf::Keyboard::R), Viewport{960, 540}, 0, a, index));
  CHECK_FALSE(s.handle(InputEvent::keyEvent(InputKind::KeyDown, sf::Keyboard::N), Viewport{960, 540}, 0, a, index));
}

TEST_CASE("Save puts a named record in the replays folder's saved folder, a path where it says", "[summary]") {
  CHECK(summaryRecordPath("final", "/r") == std::filesystem::path("/r/saved/final.kmr"));
  CHECK(summaryRecordPath("final.kmr", "/r") == std::filesystem::path("/r/saved/final.kmr"));
  CHECK(summaryRecordPath("./here/final", "/r") == std::filesystem::path("./here/final.kmr"));
  CHECK(summaryRecordPath("/tmp/x.kmr", "/r") == std::filesystem::path("/tmp/x.kmr"));
}
