#include "client/hud.h"

#include <SFML/Graphics/RectangleShape.hpp>
#include <SFML/Graphics/Text.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "client/font_lookup.h"
#include "client/help_text.h"
#include "client/hud_arms.h"

namespace kumite::client {
namespace {

bool loadFont(sf::Font& font, FontRole role) {
  const auto file = findFont(role);
  return file && font.loadFromFile(file->string());
}

sf::Color sfColour(const Rgb& c, double alpha = 1) {
  return sf::Color(c.r, c.g, c.b, static_cast<sf::Uint8>(std::lround(std::clamp(alpha, 0.0, 1.0) * 255)));
}

void rect(sf::RenderTarget& t, float x, float y, float w, float h, sf::Color c) {
  sf::RectangleShape r({w, h});
  r.setPosition(x, y);
  r.setFillColor(c);
  t.draw(r);
}

std::string fixed(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

const Rgb kGrey{190, 194, 204};

}  // namespace

std::string taskLabel(const Task& task) {
  switch (task.kind) {
    case TaskKind::Null: return "guard";
    case TaskKind::Move: return "move";
    case TaskKind::Punch:
      return std::string(task.path.curved() ? "curve " : "punch ") + (task.target == HitTarget::Head ? "head" : "chest");
  }
  return "?";
}

Hud::Hud() {
  has_font_ = loadFont(regular_, FontRole::Regular);
  has_bold_ = loadFont(bold_, FontRole::Bold);
  has_mono_ = loadFont(mono_, FontRole::Mono);
}

void Hud::text(sf::RenderTarget& t, const std::string& s, float x, float y, unsigned size, const Rgb& c, bool bold, float align,
               double alpha, bool mono) const {
  if (!has_font_) return;
  const sf::Font& font = mono && has_mono_ ? mono_ : bold && has_bold_ ? bold_ : regular_;
  sf::Text txt(sf::String::fromUtf8(s.begin(), s.end()), font, size);
  txt.setFillColor(sfColour(c, alpha));
  txt.setOutlineColor(sf::Color(0, 0, 0, static_cast<sf::Uint8>(std::lround(160 * alpha))));
  txt.setOutlineThickness(size >= 24 ? std::max(2.f, float(size) / 14.f) : 0.f);
  const sf::FloatRect b = txt.getLocalBounds();
  txt.setPosition(std::round(x - align * (b.left + b.width)), std::round(y));
  t.draw(txt);
}

void Hud::scorePanel(sf::RenderTarget& t, const HudInput& in, int fighter, bool right) const {
  const float s = std::max(0.6f, float(in.viewport.height) / 720.f);
  const float w = 300 * s, h = 84 * s, margin = 16 * s;
  const float x = right ? float(in.viewport.width) - margin - w : margin, y = 14 * s;
  const bool me = fighter == in.local;
  const Rgb c = me ? in.palette.player : in.palette.opponent;
  const int score = in.state.fighters[static_cast<std::size_t>(fighter)].score;
  rect(t, x, y, w, h, sf::Color(10, 12, 20, 170));
  rect(t, right ? x + w - 6 * s : x, y, 6 * s, h, sfColour(c));  // the fighter's colour as a tab
  const float pad = 18 * s;
  // The score is pure white (palette.text): screenshot tests look for it in this panel.
  text(t, std::to_string(score), right ? x + w - pad : x + pad, y + 8 * s, unsigned(44 * s), in.palette.text, true,
       right ? 1.f : 0.f);
  const float lx = right ? x + pad : x + w - pad;
  // Names when the session knows both (spectators, replays): "YOU" only for a player.
  const std::string& known = in.status.names[static_cast<std::size_t>(fighter)];
  const std::string name = !known.empty() ? known : me ? "YOU" : in.opponent_name;
  text(t, name, lx, y + 12 * s, unsigned(18 * s), c, true, right ? 0.f : 1.f);
  // Progress towards points_to_win.
  const float bw = 150 * s, bh = 9 * s, by = y + h - 24 * s, bx = right ? x + pad : x + w - pad - bw;
  rect(t, bx, by, bw, bh, sf::Color(255, 255, 255, 40));
  const float frac = std::clamp(float(score) / float(std::max(1, in.score_rules.points_to_win)), 0.f, 1.f);
  rect(t, right ? bx : bx + bw * (1 - frac), by, bw * frac, bh, sfColour(c));
  // Under the panel: arms still weak from a hard hit (the arm-hit rule), then arms still
  // recovering from their own scoring hit ([score] recovery_torque).
  const std::string arms = weakArmsLabel(in.state.fighters[static_cast<std::size_t>(fighter)], in.state.frame,
                                         PaperParams{}.dt);  // dt: the model requires 1/30
  const std::string recovering =
      recoveringArmsLabel(in.score_rules, in.state.fighters[static_cast<std::size_t>(fighter)], in.state.frame, PaperParams{}.dt);
  float line_y = y + h + 6 * s;
  for (const std::string& line : {arms, recovering}) {
    if (line.empty()) continue;
    text(t, line, right ? x + w - pad : x + pad, line_y, unsigned(17 * s), in.palette.hit, true, right ? 1.f : 0.f);
    line_y += 20 * s;
  }
}

void Hud::centrePanel(sf::RenderTarget& t, const HudInput& in, float w, float h, float& x, float& y) const {
  rect(t, 0, 0, float(in.viewport.width), float(in.viewport.height), sf::Color(0, 0, 0, 120));
  x = (float(in.viewport.width) - w) / 2;
  y = (float(in.viewport.height) - h) / 2;
  rect(t, x, y, w, h, sf::Color(12, 14, 24, 225));
}

void Hud::helpScreen(sf::RenderTarget& t, const HudInput& in) const {
  const float s = std::max(0.6f, float(in.viewport.height) / 720.f);
  const auto rows = controlsHelp(in.swap_buttons);
  float x = 0, y = 0;
  const float row = 27 * s;
  centrePanel(t, in, 780 * s, 110 * s + row * float(rows.size()), x, y);
  text(t, "PAUSED", x + 390 * s, y + 16 * s, unsigned(30 * s), in.palette.text, true, 0.5f);
  float ry = y + 66 * s;
  for (const auto& [input, action] : rows) {
    text(t, input, x + 372 * s, ry, unsigned(17 * s), in.palette.move, true, 1.f);
    text(t, action, x + 392 * s, ry, unsigned(17 * s), in.palette.text);
    ry += row;
  }
  text(t, "Esc: back to the match", x + 390 * s, ry + 8 * s, unsigned(15 * s), kGrey, false, 0.5f);
}

void Hud::matchOverScreen(sf::RenderTarget& t, const HudInput& in) const {
  const float s = std::max(0.6f, float(in.viewport.height) / 720.f);
  float x = 0, y = 0;
  centrePanel(t, in, 560 * s, 220 * s, x, y);
  const MatchResult r = in.state.result;
  const int winner = r == MatchResult::FirstWins ? 0 : r == MatchResult::SecondWins ? 1 : -1;
  const std::string title = winner < 0 ? "DRAW"
                            : !in.status.names[static_cast<std::size_t>(winner)].empty()
                                ? in.status.names[static_cast<std::size_t>(winner)] + " WINS"
                            : winner == in.local ? "YOU WIN"
                                                 : in.opponent_name + " WINS";
  const Rgb c = winner < 0 ? in.palette.text : winner == in.local ? in.palette.player : in.palette.opponent;
  text(t, title, x + 280 * s, y + 24 * s, unsigned(48 * s), c, true, 0.5f);
  const auto& f = in.state.fighters;
  text(t,
       std::to_string(f[static_cast<std::size_t>(in.local)].score) + " : " +
           std::to_string(f[static_cast<std::size_t>(1 - in.local)].score),
       x + 280 * s, y + 96 * s, unsigned(32 * s), in.palette.text, true, 0.5f);
  text(t, "R: new match     Q: quit     Esc: controls", x + 280 * s, y + 164 * s, unsigned(17 * s), kGrey, false, 0.5f);
}

void Hud::overlay(sf::RenderTarget& t, const HudInput& in) const {
  const float s = std::max(0.6f, float(in.viewport.height) / 720.f);
  std::vector<std::string> lines;
  const double ms = in.timing.frame_ms;
  lines.push_back("frame " + std::to_string(in.state.frame) + "   draw " + fixed(ms, 1) + " ms (" +
                  fixed(ms > 0 ? 1000 / ms : 0, 0) + " fps)");
  const PlannerStats& p = in.status.planner;
  lines.push_back("planner " + fixed(p.last_ms, 1) + " ms" +
                  (p.budget_ms > 0 ? " / " + fixed(p.budget_ms, 1) + " ms budget" : "") + ", " + std::to_string(p.generations) +
                  "/" + std::to_string(p.generations_budget) + " generations");
  lines.push_back("game speed " + fixed(in.game_speed, 2) + "x" + (in.paused ? " (paused)" : ""));
  const SessionStatus& st = in.status;
  std::string net;
  if (st.rtt_ms > 0) net += "rtt " + fixed(st.rtt_ms, 0) + " ms  ";
  if (st.input_delay > 0) net += "input delay " + std::to_string(st.input_delay) + "  ";
  if (st.stalls > 0) net += "stalls " + std::to_string(st.stalls) + "  ";
  if (st.desyncs > 0) net += "desyncs " + std::to_string(st.desyncs) + "  ";
  if (st.bytes_in_per_s > 0 || st.bytes_out_per_s > 0)
    net += "in " + fixed(st.bytes_in_per_s / 1000, 1) + " kB/s  out " + fixed(st.bytes_out_per_s / 1000, 1) + " kB/s";
  if (st.waiting) net += "waiting";
  if (!net.empty()) lines.push_back(net);
  const float x = 16 * s, y = 112 * s, lh = 19 * s;
  rect(t, x, y, 560 * s, lh * float(lines.size()) + 12 * s, sf::Color(0, 0, 0, 170));
  for (std::size_t i = 0; i < lines.size(); ++i)
    text(t, lines[i], x + 8 * s, y + 6 * s + lh * float(i), unsigned(14 * s), kGrey, false, 0, 1, true);
}

void Hud::networkLine(sf::RenderTarget& t, const HudInput& in) const {
  const float s = std::max(0.6f, float(in.viewport.height) / 720.f);
  const SessionStatus& st = in.status;
  const std::string line = "round trip " + (st.rtt_ms > 0 ? fixed(st.rtt_ms, 0) + " ms" : std::string("measuring")) +
                           "   input delay " + std::to_string(st.input_delay) + (st.input_delay == 1 ? " frame" : " frames");
  text(t, line, float(in.viewport.width) / 2, 40 * s, unsigned(15 * s), kGrey, false, 0.5f);
}

void Hud::warning(sf::RenderTarget& t, const HudInput& in, const std::string& s, float y) const {
  // A band in the hit colour across the middle: seen even while watching the fighters.
  const float sc = std::max(0.6f, float(in.viewport.height) / 720.f);
  const float w = 620 * sc, h = 40 * sc, x = (float(in.viewport.width) - w) / 2;
  rect(t, x, y, w, h, sfColour(in.palette.hit, 0.85));
  text(t, s, x + w / 2, y + 8 * sc, unsigned(20 * sc), in.palette.text, true, 0.5f);
}

void Hud::draw(sf::RenderTarget& t, const HudInput& in) const {
  const float s = std::max(0.6f, float(in.viewport.height) / 720.f);
  const float W = float(in.viewport.width), H = float(in.viewport.height);
  if (in.flash > 0)
    rect(t, 0, 0, W, H, sf::Color(255, 250, 235, static_cast<sf::Uint8>(std::lround(std::min(1.0, in.flash) * 140))));
  for (const ScreenPopup& p : in.popups)
    if (p.points > 0)
      text(t, "+" + std::to_string(p.points), float(p.pixel.x()), float(p.pixel.y()), unsigned((26 + 2 * p.points) * s), p.colour,
           true, 0.5f, p.alpha);
    else
      text(t, "blocked", float(p.pixel.x()), float(p.pixel.y()), unsigned(20 * s), p.colour, true, 0.5f, p.alpha);

  scorePanel(t, in, in.local, false);
  scorePanel(t, in, 1 - in.local, true);
  text(t, in.round_label.empty() ? "first to " + std::to_string(in.score_rules.points_to_win) : in.round_label, W / 2, 18 * s,
       unsigned(15 * s), kGrey, false, 0.5f);

  // Bottom line: the hands' tasks (left), the speed and the help hint (right).
  const float by = H - 36 * s;
  rect(t, 0, by - 8 * s, W, 44 * s, sf::Color(10, 12, 20, 130));
  float x = 18 * s;
  if (in.status.spectating) {
    // Both players' hands, each in its fighter's colour.
    for (int f = 0; f < 2; ++f) {
      const FighterTasks& ft = in.tasks[static_cast<std::size_t>(f)];
      const std::string label = in.status.names[static_cast<std::size_t>(f)] + ": " + taskLabel(ft[0]) + " / " + taskLabel(ft[1]);
      text(t, label, x, by, unsigned(17 * s), f == 0 ? in.palette.player : in.palette.opponent, true);
      x += 300 * s;
    }
    const std::string where =
        in.status.watching_from.empty()
            ? "watching, " + fixed(in.status.behind_live_s, 1) + " s behind live  \xC2\xB7  " +
                  std::to_string(in.status.spectators) + " watching"
            : "watching " + in.status.watching_from + ", " + fixed(in.status.behind_live_s, 1) + " s behind the stream";
    text(t, where, W / 2, 40 * s, unsigned(17 * s), in.palette.text, true, 0.5f);
  } else {
    for (int h = 0; h < 2; ++h) {
      const Task& task = in.local_tasks[static_cast<std::size_t>(h)];
      const Rgb c = task.kind == TaskKind::Punch ? in.palette.punch : task.kind == TaskKind::Move ? in.palette.move : kGrey;
      const std::string label = std::string(h == 0 ? "left hand: " : "right hand: ") + taskLabel(task);
      text(t, label, x, by, unsigned(17 * s), c, task.kind != TaskKind::Null);
      x += 250 * s;
    }
  }
  std::string right = "speed " + fixed(in.game_speed, 2) + "x";
  if (!in.status.spectating && in.status.spectators > 0) right = std::to_string(in.status.spectators) + " watching   " + right;
  if (!in.sound)
    right += "   no sound";
  else if (in.muted)
    right += "   muted";
  right += "   Esc: controls";
  text(t, right, W - 18 * s, by, unsigned(17 * s), in.palette.text, false, 1.f);

  for (std::size_t i = 0; i < in.notices.size(); ++i)
    text(t, in.notices[i], W / 2, 110 * s + 24 * s * float(i), unsigned(17 * s), in.palette.move, false, 0.5f);
  if (in.network) networkLine(t, in);
  if (in.status.waiting)
    warning(t, in,
            in.status.spectating ? "waiting for the host's stream\xE2\x80\xA6"
            : in.network         ? "opponent's actions are late: waiting\xE2\x80\xA6"
                                 : "waiting for opponent\xE2\x80\xA6",
            H * 0.3f);
  if (in.desync_corrected) warning(t, in, "desync corrected: the host's state was loaded", H * 0.3f + 48 * s);
  if (in.overlay) overlay(t, in);

  if (in.summary && !in.help) return;  // the match summary takes the result screen's place
  if (in.state.result != MatchResult::Running && !in.help)
    matchOverScreen(t, in);
  else if (in.help)
    helpScreen(t, in);
  else if (in.paused)
    text(t, "PAUSED  (Space to resume)", W / 2, H * 0.42f, unsigned(30 * s), in.palette.text, true, 0.5f);
}

}  // namespace kumite::client
