#include "client/match_summary.h"

#include <SFML/Graphics/RectangleShape.hpp>
#include <SFML/Graphics/VertexArray.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace kumite::client {
namespace {

// The layout in the 720-line scale (times s): a panel of kW x kH, centred.
constexpr float kW = 820, kH = 520;

float scaleOf(const Viewport& v) { return std::max(0.6f, float(v.height) / 720.f); }

struct Panel {
  float x, y, s;
};
Panel panelOf(const Viewport& v) {
  const float s = scaleOf(v);
  return {(float(v.width) - kW * s) / 2, (float(v.height) - kH * s) / 2, s};
}

sf::Color sf(const Rgb& c, sf::Uint8 a = 255) { return sf::Color(c.r, c.g, c.b, a); }

void rect(sf::RenderTarget& t, float x, float y, float w, float h, sf::Color fill, sf::Color outline = sf::Color::Transparent) {
  sf::RectangleShape r({w, h});
  r.setPosition(x, y);
  r.setFillColor(fill);
  if (outline.a) {
    r.setOutlineColor(outline);
    r.setOutlineThickness(1.5f);
  }
  t.draw(r);
}

const Rgb kGrey{190, 194, 204};

std::string handName(int hand) { return hand == 0 ? "left" : "right"; }
std::string targetWord(HitTarget t) { return t == HitTarget::Head ? "head" : "chest"; }

std::string defaultName() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "match-%Y%m%d-%H%M%S", &tm);
  return buf;
}

// The key as typed into the name field, or 0.
char typed(const InputEvent& e) {
  if (e.key >= sf::Keyboard::A && e.key <= sf::Keyboard::Z) return char((e.shift ? 'A' : 'a') + (e.key - sf::Keyboard::A));
  if (e.key >= sf::Keyboard::Num0 && e.key <= sf::Keyboard::Num9) return char('0' + (e.key - sf::Keyboard::Num0));
  if (e.key == sf::Keyboard::Hyphen || e.key == sf::Keyboard::Subtract) return e.shift ? '_' : '-';
  if (e.key == sf::Keyboard::Period) return '.';
  return 0;
}

}  // namespace

MatchSummary::MatchSummary(SummaryHooks hooks) : hooks_(std::move(hooks)) {}

void MatchSummary::reset() {
  naming_ = false;
  name_.clear();
  message_.clear();
}

std::vector<SummaryButton> MatchSummary::buttons(const Viewport& v, std::size_t hardest) const {
  const Panel p = panelOf(v);
  const float s = p.s;
  std::vector<SummaryButton> b;
  const float bw = 230 * s, bh = 44 * s, by = p.y + (kH - 64) * s;
  float bx = p.x + 35 * s;
  if (hooks_.can_rematch) b.push_back({"rematch", "Rematch (R)", SummaryAction::Rematch, 0, bx, by, bw, bh});
  bx += 260 * s;
  if (hooks_.save)
    b.push_back({"save", naming_ ? "Save (Enter)" : "Save the record (N)", SummaryAction::Save, 0, bx, by, bw, bh});
  bx += 260 * s;
  b.push_back({"menu", "Menu (Q)", SummaryAction::Menu, 0, bx, by, bw, bh});
  for (std::size_t i = 0; i < std::min<std::size_t>(hardest, 3); ++i)
    b.push_back({"hit" + std::to_string(i + 1), "", SummaryAction::WatchHit, int(i), p.x + 470 * s,
                 p.y + (272 + 44 * float(i)) * s, 320 * s, 36 * s});
  return b;
}

bool MatchSummary::handle(const InputEvent& e, const Viewport& v, std::size_t hardest, SummaryAction& action, int& index) {
  action = SummaryAction::None;
  if (e.kind == InputKind::MouseDown && e.button == sf::Mouse::Left) {
    for (const SummaryButton& b : buttons(v, hardest))
      if (e.x >= b.x && e.x <= b.x + b.w && e.y >= b.y && e.y <= b.y + b.h) {
        action = b.action;
        index = b.index;
        if (action == SummaryAction::Save && !naming_) {
          naming_ = true;  // the first click asks for the name; Enter or a second click saves
          if (name_.empty()) name_ = defaultName();
          action = SummaryAction::None;
        }
        return true;
      }
    return false;
  }
  if (e.kind != InputKind::KeyDown) return false;
  if (naming_) {
    // The name field takes the keyboard until Enter or Esc.
    if (e.key == sf::Keyboard::Enter) {
      action = SummaryAction::Save;
    } else if (e.key == sf::Keyboard::Escape) {
      naming_ = false;
    } else if (e.key == sf::Keyboard::Backspace) {
      if (!name_.empty()) name_.pop_back();
    } else if (const char c = typed(e); c && name_.size() < 80) {
      name_ += c;
    }
    return true;
  }
  switch (e.key) {
    case sf::Keyboard::R:
      if (!hooks_.can_rematch) return false;
      action = SummaryAction::Rematch;
      return true;
    case sf::Keyboard::N:
      if (!hooks_.save) return false;
      naming_ = true;
      if (name_.empty()) name_ = defaultName();
      return true;
    case sf::Keyboard::Q: action = SummaryAction::Menu; return true;
    default: return false;
  }
}

void MatchSummary::save() {
  naming_ = false;
  if (!hooks_.save) return;
  if (name_.empty()) name_ = defaultName();
  try {
    message_ = "saved to " + hooks_.save(name_).string();
  } catch (const std::exception& e) {
    message_ = std::string("cannot save: ") + e.what();
  }
}

void MatchSummary::draw(sf::RenderTarget& t, const Viewport& v, const SummaryInput& in, const Hud& hud) const {
  const Panel p = panelOf(v);
  const float s = p.s;
  const auto px = [&](float x) { return p.x + x * s; };
  const auto py = [&](float y) { return p.y + y * s; };
  const auto font = [&](float size) { return unsigned(size * s); };
  rect(t, p.x, p.y, kW * s, kH * s, sf::Color(10, 12, 22, 228), sf(kGrey, 90));

  // The winner and the points.
  const int me = in.local, them = 1 - in.local;
  const MatchResult r = in.state.result;
  const int winner = r == MatchResult::FirstWins ? 0 : r == MatchResult::SecondWins ? 1 : -1;
  const std::string title = r == MatchResult::Running        ? "MATCH STOPPED"
                            : winner < 0                     ? "DRAW"
                            : winner == me && !in.spectating ? "YOU WIN"
                                                             : in.names[winner] + " WINS";
  const Rgb tc = winner < 0 ? in.palette.text : winner == me ? in.palette.player : in.palette.opponent;
  hud.label(t, title, px(kW / 2), py(14), font(40), tc, true, 0.5f);
  const auto& f = in.state.fighters;
  char line[200];
  std::snprintf(line, sizeof line, "%d : %d      first to %d  \xC2\xB7  %.1f s of match time", f[std::size_t(me)].score,
                f[std::size_t(them)].score, in.points_to_win, in.tally.lastFrame() * in.frame_seconds);
  hud.label(t, line, px(kW / 2), py(66), font(20), in.palette.text, true, 0.5f);

  // Hits by target and hand: one row per fighter.
  const float cols[] = {200, 320, 440, 560, 680};
  const char* heads[] = {"head, left", "head, right", "chest, left", "chest, right", "points"};
  for (int c = 0; c < 5; ++c) hud.label(t, heads[c], px(cols[c]), py(104), font(15), kGrey, false, 0.5f);
  for (int row = 0; row < 2; ++row) {
    const int who = row == 0 ? me : them;
    const float y = py(128 + 26 * float(row));
    const Rgb c = who == me ? in.palette.player : in.palette.opponent;
    hud.label(t, in.names[who], px(30), y, font(17), c, true);
    int col = 0;
    for (HitTarget target : {HitTarget::Head, HitTarget::Chest})
      for (int hand = 0; hand < 2; ++hand) {
        const HandTally h = in.tally.of(who, target, hand);
        std::snprintf(line, sizeof line, "%d (%d pts)", h.hits, h.points);
        hud.label(t, line, px(cols[col++]), y, font(16), h.hits ? in.palette.text : kGrey, false, 0.5f);
      }
    hud.label(t, std::to_string(f[std::size_t(who)].score), px(cols[4]), y, font(17), in.palette.text, true, 0.5f);
  }

  // The strongest hit.
  if (const auto best = in.tally.strongest()) {
    std::snprintf(line, sizeof line, "strongest hit: %s, %s hand to the %s, %d points at %.1f m/s (%.1f s)",
                  best->fighter == me ? "yours" : in.names[best->fighter].c_str(), handName(best->hand).c_str(),
                  targetWord(best->target).c_str(), best->points, best->speed, best->frame * in.frame_seconds);
    hud.label(t, line, px(kW / 2), py(192), font(16), in.palette.move, false, 0.5f);
  } else {
    hud.label(t, "no scoring hit", px(kW / 2), py(192), font(16), kGrey, false, 0.5f);
  }

  // The chart: both scores over match time, a step at each hit.
  const float cx = px(50), cy = py(240), cw = 380 * s, ch = 170 * s;
  rect(t, cx, cy, cw, ch, sf::Color(24, 28, 42, 230));
  const std::vector<ScorePoint> line_points = in.tally.timeline();
  int top = std::max({1, f[0].score, f[1].score});
  for (const ScorePoint& q : line_points) top = std::max({top, q.first, q.second});
  const double end = std::max<double>(1, in.tally.lastFrame());
  for (int who : {them, me}) {  // the player's line on top
    sf::VertexArray strip(sf::LineStrip);
    int prev = 0;
    for (const ScorePoint& q : line_points) {
      const int v2 = who == 0 ? q.first : q.second;
      const float x = cx + float(q.frame / end) * cw;
      strip.append(
          sf::Vertex({x, cy + ch - float(prev) / float(top) * ch}, sf(who == me ? in.palette.player : in.palette.opponent)));
      strip.append(
          sf::Vertex({x, cy + ch - float(v2) / float(top) * ch}, sf(who == me ? in.palette.player : in.palette.opponent)));
      prev = v2;
    }
    // Two pixels wide: draw it again one pixel up.
    t.draw(strip);
    for (std::size_t i = 0; i < strip.getVertexCount(); ++i) strip[i].position.y -= 1;
    t.draw(strip);
  }
  hud.label(t, "score over match time", cx, cy - 22 * s, font(14), kGrey);
  hud.label(t, std::to_string(top), cx - 6 * s, cy - 2 * s, font(13), kGrey, false, 1.f);
  hud.label(t, "0", cx - 6 * s, cy + ch - 14 * s, font(13), kGrey, false, 1.f);
  std::snprintf(line, sizeof line, "%.1f s", end * in.frame_seconds);
  hud.label(t, line, cx + cw, cy + ch + 4 * s, font(13), kGrey, false, 1.f);

  // The hardest hits, to watch again; the name field; the buttons.
  const auto all = buttons(v, in.hardest.size());
  if (!in.hardest.empty()) hud.label(t, "watch again at 1.0x:", px(470), py(244), font(15), kGrey);
  for (const SummaryButton& b : all) {
    const bool main_row = b.action != SummaryAction::WatchHit;
    rect(t, b.x, b.y, b.w, b.h, main_row ? sf::Color(40, 46, 70, 240) : sf::Color(30, 34, 52, 240), sf(kGrey, 140));
    std::string label = b.label;
    if (b.action == SummaryAction::WatchHit) {
      const Hit& h = in.hardest[std::size_t(b.index)];
      std::snprintf(line, sizeof line, "F%d: %s, %d pts, %.1f m/s (%.1f s)", 5 + b.index,
                    h.fighter == me ? "your hit" : "their hit", h.points, h.speed, h.frame * in.frame_seconds);
      label = line;
    }
    hud.label(t, label, b.x + b.w / 2, b.y + (main_row ? 11 : 8) * s, font(main_row ? 18 : 15),
              main_row ? in.palette.text : in.palette.move, main_row, 0.5f);
  }
  if (naming_) {
    rect(t, px(470), py(410), 320 * s, 30 * s, sf::Color(0, 0, 0, 200), sf(in.palette.move, 200));
    hud.label(t, "name: " + name_ + "_", px(478), py(415), font(15), in.palette.text);
    hud.label(t, "Enter: save   Esc: cancel", px(470), py(380), font(14), kGrey);
  } else if (!message_.empty()) {
    hud.label(t, message_, px(kW / 2), py(kH - 88), font(14), in.palette.move, false, 0.5f);
  }
  if (!hooks_.can_rematch && message_.empty() && !naming_)
    hud.label(t, in.spectating ? "the match is over" : "a network match is not restarted: host or join again from the menu",
              px(kW / 2), py(kH - 88), font(14), kGrey, false, 0.5f);
}

std::filesystem::path summaryRecordPath(const std::string& name, const std::filesystem::path& folder) {
  std::filesystem::path p = name.find('/') != std::string::npos ? std::filesystem::path(name) : folder / "saved" / name;
  if (p.extension() != ".kmr") p += ".kmr";
  return p;
}

}  // namespace kumite::client
