#include "client/client_app.h"

#include <SFML/Graphics/RectangleShape.hpp>
#include <SFML/System/Clock.hpp>
#include <SFML/System/Err.hpp>
#include <SFML/System/Sleep.hpp>
#include <SFML/Window/Clipboard.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <sstream>
#include <utility>

#include "client/highlights.h"
#include "client/interpolate.h"
#include "client/screenshot.h"
#include "client/script_input.h"
#include "client/settings_file.h"
#include "kumite/control/punch_path.h"

namespace kumite::client {
namespace {

constexpr double kHitGlowSeconds = 0.6;  // wall time a hit target stays red
constexpr double kNoticeSeconds = 5;
constexpr double kMaxFrameSeconds = 0.25;  // a longer stall (a dragged window) is not game time

sf::ContextSettings glSettings() {
  sf::ContextSettings s;
  s.depthBits = 24;
  s.stencilBits = 8;
  s.antialiasingLevel = 4;
  return s;
}

std::string taskWord(const Task& t) {
  char buf[96];
  switch (t.kind) {
    case TaskKind::Null: return "guard";
    case TaskKind::Punch:
      return std::string(t.path.curved() ? "curve:" : "punch:") + (t.target == HitTarget::Head ? "head" : "chest");
    case TaskKind::Move:
      std::snprintf(buf, sizeof buf, "move:%.3f,%.3f,%.3f", t.position.x(), t.position.y(), t.position.z());
      return buf;
  }
  return "?";
}

const char* targetName(ClickTarget t) {
  switch (t) {
    case ClickTarget::Head: return "the opponent's head";
    case ClickTarget::Chest: return "the opponent's chest";
    case ClickTarget::OpponentHand: return "the opponent's hand";
    case ClickTarget::OwnHand: return "your hand";
    case ClickTarget::Pixel: break;
  }
  return "the pixel";
}

}  // namespace

ClientApp::ClientApp(Session& session, LocalSession* stepper, HitSounds& sounds, const ClientOptions& options,
                     std::vector<ScriptCommand> script, std::string opponent_name)
    : session_(session),
      stepper_(stepper),
      model_(session.model()),
      options_(options),
      palette_(palette(options.palette)),
      script_(std::move(script)),
      opponent_name_(std::move(opponent_name)),
      view_(session.model()),
      picker_(view_, session.localFighter()),
      controls_(session, camera_, picker_, ControlsConfig{options.swap_buttons}),
      sounds_(sounds) {
  windowed_size_ = options.size;
  openWindow(options.fullscreen);
  sounds_.setVolume(options.volume);
  if (!sounds_.available() && !options.mute && options.volume > 0)
    std::fprintf(stderr, "kumite: playing without sound (%s)\n", sounds_.problem().c_str());
  // A HUD without words hides the scores' meaning, the help and every warning: refuse it.
  if (options.hud && !hud_.hasFont())
    throw std::runtime_error("no scalable font found by fontconfig (install fonts-dejavu-core), or play with --no-hud");
  last_frame_ = session_.current().frame;
  refreshView(1);
}

ClientApp::~ClientApp() = default;

void ClientApp::openWindow(bool fullscreen) {
  // SFML warns on sf::err() when the context is not exactly what was asked for (Xvfb has no
  // multisampling); it still works, so keep that out of the player's terminal.
  std::ostringstream log;
  std::streambuf* old = sf::err().rdbuf(log.rdbuf());
  const std::string title = "Kumite - you vs " + opponent_name_;
  if (fullscreen)
    window_.create(sf::VideoMode::getDesktopMode(), title, sf::Style::Fullscreen, glSettings());
  else
    window_.create(sf::VideoMode(windowed_size_.width, windowed_size_.height), title,
                   sf::Style::Titlebar | sf::Style::Close | sf::Style::Resize, glSettings());
  sf::err().rdbuf(old);
  fullscreen_ = fullscreen;
  window_.setVerticalSyncEnabled(true);
  window_.setKeyRepeatEnabled(false);  // held keys are states (W/S, A/D), not repeats
  const sf::Vector2u size = window_.getSize();
  window_.setView(sf::View(sf::FloatRect(0, 0, float(size.x), float(size.y))));
  controls_.setViewport({int(size.x), int(size.y)});
  // A new window is a new GL context: the renderer's buffers are made again in it.
  renderer_ = std::make_unique<SceneRenderer>(window_.getSettings().stencilBits > 0);
}

void ClientApp::input(const InputEvent& original) {
  InputEvent e = original;
  if (e.kind == InputKind::KeyDown || e.kind == InputKind::KeyUp) {
    e.key = options_.keys.translate(e.key);  // the player's bindings (settings file, --keys.NAME)
    if (e.key == sf::Keyboard::Unknown) return;
    if (e.key == sf::Keyboard::F11) {
      if (e.kind == InputKind::KeyDown) openWindow(!fullscreen_);
      return;
    }
  }
  if (tutorial_ && tutorial_->done() && e.kind == InputKind::KeyDown && e.key == sf::Keyboard::Q) {
    controls_.ui().quit = true;  // the tutorial's last step says so
    return;
  }
  if (inviteShows() && inviteInput(e)) return;
  // The Save field types the keys as pressed; the summary's buttons take the bound keys.
  if (summaryShows() && summaryInput(summary_->naming() ? original : e)) return;
  if (e.kind == InputKind::MouseMove || e.kind == InputKind::MouseDown || e.kind == InputKind::MouseUp) mouse_ = {e.x, e.y};
  if (e.kind == InputKind::Resized) {
    window_.setView(sf::View(sf::FloatRect(0, 0, float(e.x), float(e.y))));
    if (!fullscreen_ && e.x >= 320 && e.y >= 320) windowed_size_ = {unsigned(e.x), unsigned(e.y)};
  }
  if (mode_ && e.kind != InputKind::Resized && e.kind != InputKind::Closed && mode_->handle(e, controls_.viewport())) return;
  controls_.handle(e);
}

void ClientApp::saveSettings() const {
  // Only what the player changed in the window: a one-off --speed on the command line is
  // not made permanent.
  if (options_.settings_file.empty()) return;
  std::vector<std::pair<std::string, std::string>> changes;
  if (std::abs(session_.gameSpeed() - options_.speed) > 1e-9) {
    char speed[32];
    std::snprintf(speed, sizeof speed, "%g", session_.gameSpeed());
    changes.emplace_back("speed", speed);
  }
  if (fullscreen_ != options_.fullscreen) changes.emplace_back("fullscreen", fullscreen_ ? "true" : "false");
  if (windowed_size_.width != options_.size.width || windowed_size_.height != options_.size.height)
    changes.emplace_back("size", std::to_string(windowed_size_.width) + "x" + std::to_string(windowed_size_.height));
  if (changes.empty()) return;
  try {
    client::saveSettings(options_.settings_file, changes);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kumite: settings not saved: %s\n", e.what());
  }
}

void ClientApp::refreshView(double blend) {
  view_.load(interpolateState(model_, session_.previous(), session_.current(), blend));
  const int me = session_.localFighter();
  const Eigen::Vector3d mine = view_.bonePose(me, model_.pelvis).position,
                        theirs = view_.bonePose(1 - me, model_.pelvis).position;
  // The orbit's pivot: a little in front of the player's fighter, towards the opponent, at
  // chest height, so both stay in view as the camera turns.
  Eigen::Vector3d pivot = mine + 0.35 * (theirs - mine);
  pivot.z() = 1.2;
  Eigen::Vector3d forward = view_.fighterFrame(me).linear().col(0);
  if (mode_) mode_->placeCamera(pivot, forward);
  camera_.follow(pivot, forward);
}

void ClientApp::setSummary(SummaryHooks hooks) { summary_ = std::make_unique<MatchSummary>(std::move(hooks)); }

bool ClientApp::summaryShows() const {
  // Hidden while an instant replay shows earlier frames, and under the Esc screen.
  return summary_ && ended_frame_ >= 0 && session_.current().frame >= ended_frame_ && !controls_.ui().help;
}

std::vector<Hit> ClientApp::hardestHits() const {
  return summary_ && summary_->hooks().hardest_hits ? summary_->hooks().hardest_hits() : std::vector<Hit>{};
}

bool ClientApp::summaryInput(const InputEvent& e) {
  SummaryAction action = SummaryAction::None;
  int index = 0;
  if (!summary_->handle(e, controls_.viewport(), hardestHits().size(), action, index)) return false;
  switch (action) {
    case SummaryAction::None: break;
    case SummaryAction::Rematch:
      // The same path as R on the result screen: the controls restart the match.
      controls_.handle(InputEvent::keyEvent(InputKind::KeyDown, sf::Keyboard::R));
      controls_.handle(InputEvent::keyEvent(InputKind::KeyUp, sf::Keyboard::R));
      break;
    case SummaryAction::Save:
      summary_->save();
      std::printf("summary: %s\n", summary_->message().c_str());
      std::fflush(stdout);
      break;
    case SummaryAction::Menu:
      menu_chosen_ = true;
      controls_.ui().quit = true;
      break;
    case SummaryAction::WatchHit:
      // The instant replay's key for that hit (F5-F7).
      if (mode_)
        mode_->handle(InputEvent::keyEvent(InputKind::KeyDown, static_cast<sf::Keyboard::Key>(sf::Keyboard::F5 + index)),
                      controls_.viewport());
      break;
  }
  return true;
}

void ClientApp::drawSummary() {
  const int me = session_.localFighter();
  const SessionStatus status = session_.status();
  SummaryInput in(session_.current(), tally_, palette_);
  in.local = me;
  if (status.spectating) {
    in.names[0] = status.names[0];
    in.names[1] = status.names[1];
  } else {
    in.names[me] = "you";
    in.names[1 - me] = opponent_name_;
  }
  in.spectating = status.spectating;
  in.points_to_win = model_.score.points_to_win;
  in.frame_seconds = model_.paper.dt;
  in.hardest = hardestHits();
  summary_->draw(window_, controls_.viewport(), in, hud_);
}

bool ClientApp::inviteShows() const { return invite_ && session_.current().frame == 0 && !summaryShows(); }

bool ClientApp::inviteInput(const InputEvent& e) {
  if (e.kind != InputKind::MouseDown || e.button != sf::Mouse::Left) return false;
  const Viewport vp = controls_.viewport();
  for (const InviteButton& b : inviteButtons(*invite_, vp.width, vp.height))
    if (e.x >= b.x && e.x <= b.x + b.w && e.y >= b.y && e.y <= b.y + b.h) {
      const std::string& command = invite_->commands[b.command];
      sf::Clipboard::setString(sf::String::fromUtf8(command.begin(), command.end()));
      notices_.push_back({"copied to the clipboard: " + command, wall_ + kNoticeSeconds});
      std::printf("invite: copied %s\n", command.c_str());
      std::fflush(stdout);
      return true;
    }
  return false;
}

void ClientApp::drawInvite() {
  const Viewport vp = controls_.viewport();
  const float s = std::max(0.6f, float(vp.height) / 720.f), x = (float(vp.width) - 760 * s) / 2, y = float(vp.height) * 0.3f;
  const auto buttons = inviteButtons(*invite_, vp.width, vp.height);
  sf::RectangleShape panel({760 * s, (70 + 40 * float(buttons.size())) * s});
  panel.setPosition(x, y);
  panel.setFillColor(sf::Color(10, 12, 22, 225));
  window_.draw(panel);
  hud_.label(window_, "Tell your friend to run:", x + 20 * s, y + 14 * s, unsigned(20 * s), palette_.text, true);
  for (const InviteButton& b : buttons) {
    hud_.label(window_, invite_->commands[b.command], x + 20 * s, b.y + 5 * s, unsigned(18 * s), palette_.move, true);
    sf::RectangleShape r({b.w, b.h});
    r.setPosition(b.x, b.y);
    r.setFillColor(sf::Color(40, 46, 70, 240));
    r.setOutlineColor(sf::Color(190, 194, 204, 160));
    r.setOutlineThickness(1.5f);
    window_.draw(r);
    hud_.label(window_, "Copy", b.x + b.w / 2, b.y + 5 * s, unsigned(17 * s), palette_.text, true, 0.5f);
  }
}

void ClientApp::checkTutorial() {
  const int me = session_.localFighter();
  TutorialView v;
  v.frame = session_.current().frame;
  v.hits = std::exchange(tutorial_hits_, {});
  v.tasks = session_.tasks()[static_cast<std::size_t>(me)];
  for (int h = 0; h < 2; ++h) v.hands[static_cast<std::size_t>(h)] = view_.handPosition(me, h);
  v.rail = session_.current().fighters[static_cast<std::size_t>(me)].rail_pos;
  v.camera_yaw = camera_.angles().yaw;
  v.camera_pitch = camera_.angles().pitch;
  v.game_speed = session_.gameSpeed();
  const std::size_t was = tutorial_->step();
  if (!tutorial_->observe(v)) return;
  const TutorialStep& done = Tutorial::steps()[was];
  notices_.push_back({"done: " + done.title, wall_ + kNoticeSeconds});
  std::printf("tutorial: step %zu done (%s) at frame %u\n", was + 1, done.name.c_str(), v.frame);
  std::fflush(stdout);
}

namespace {

// `text` in lines of at most `width` characters, broken between words.
std::vector<std::string> wrap(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::istringstream words(text);
  std::string line;
  for (std::string w; words >> w;) {
    if (!line.empty() && line.size() + 1 + w.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + w;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace

void ClientApp::drawTutorial() {
  const Viewport vp = controls_.viewport();
  const float s = std::max(0.6f, float(vp.height) / 720.f), W = float(vp.width);
  const auto& steps = Tutorial::steps();
  std::vector<std::string> hint;
  std::string title;
  if (tutorial_->done()) {
    title = "Tutorial done: that is middle-level control";
    hint = wrap("Play against the AI or practise from the menu. Q: back to the menu.", 84);
  } else {
    title = "Step " + std::to_string(tutorial_->step() + 1) + " of " + std::to_string(steps.size()) + ": " +
            steps[tutorial_->step()].title;
    hint = wrap(steps[tutorial_->step()].hint, 84);
    if (const std::string p = tutorial_->progress(); !p.empty()) hint.push_back(p);
  }
  // Above the bottom line of the HUD (the hands' tasks), clear of the scores and the notices.
  const float w = 760 * s, h = (44 + 22 * float(hint.size())) * s, x = (W - w) / 2, y = float(vp.height) - 56 * s - h;
  sf::RectangleShape panel({w, h});
  panel.setPosition(x, y);
  panel.setFillColor(sf::Color(10, 12, 22, 215));
  panel.setOutlineColor(sf::Color(palette_.move.r, palette_.move.g, palette_.move.b, 200));
  panel.setOutlineThickness(1.5f);
  window_.draw(panel);
  hud_.label(window_, title, W / 2, y + 8 * s, unsigned(20 * s), tutorial_->done() ? palette_.player : palette_.text, true, 0.5f);
  for (std::size_t i = 0; i < hint.size(); ++i)
    hud_.label(window_, hint[i], W / 2, y + (38 + 22 * float(i)) * s, unsigned(15 * s), palette_.move, false, 0.5f);
}

void ClientApp::drainSessionEvents(double wall_now) {
  const MatchState& cur = session_.current();
  if (cur.frame < last_frame_) effects_.clear();  // a new match (or an instant replay)
  last_frame_ = cur.frame;
  for (const auto& [f, h] : blocks_.update(cur))
    effects_.blocked(view_.handPosition(f, h), lighter(f == session_.localFighter() ? palette_.player : palette_.opponent, 0.6));
  if (controls_.ui().restarts != restarts_seen_) {  // a new match: the summary counts afresh
    restarts_seen_ = controls_.ui().restarts;
    tally_.reset();
    ended_frame_ = -1;
    if (summary_) summary_->reset();
  }
  tally_.reached(cur.frame);
  if (cur.result != MatchResult::Running && ended_frame_ < 0) ended_frame_ = cur.frame;
  const int me = session_.localFighter();
  for (const SessionEvent& e : session_.pollEvents()) {
    switch (e.kind) {
      case SessionEvent::Kind::Hit: {
        const Hit& h = e.hit;
        const bool mine = h.fighter == me;
        const Eigen::Vector3d where = view_.handPosition(h.fighter, h.hand);
        // Popups in a light tint of the scorer's colour: readable on the dark backdrop.
        const Rgb text = lighter(mine ? palette_.player : palette_.opponent, 0.45);
        effects_.hit(where, h.points, palette_.hit, text, (std::uint64_t(h.frame) << 2) | std::uint64_t(h.fighter * 2 + h.hand));
        if (!controls_.ui().muted) sounds_.play(h.points, mine);
        tally_.add(h);  // an instant replay's hits again are not counted twice
        if (tutorial_) tutorial_hits_.push_back(h);
        break;
      }
      case SessionEvent::Kind::MatchOver:
        // The HUD reads the result from the state; a network match that stopped at its agreed
        // frame is over without a winner.
        if (ended_frame_ < 0) ended_frame_ = std::max<std::int64_t>(e.frame, cur.frame);
        break;
      case SessionEvent::Kind::DesyncDetected:
        notices_.push_back({"desync at frame " + std::to_string(e.frame) + ": " + e.text, wall_now + kNoticeSeconds});
        break;
      case SessionEvent::Kind::DesyncCorrected:
        notices_.push_back({"desync corrected: " + e.text, wall_now + kNoticeSeconds});
        desync_warning_until_ = wall_now + kNoticeSeconds;
        break;
      case SessionEvent::Kind::PeerLost: notices_.push_back({"opponent lost: " + e.text, wall_now + 3600}); break;
      case SessionEvent::Kind::Message:
        if (auto in = inviteOf(e.text)) {
          // Shown in its own panel, with Copy buttons (and as a notice, as every message).
          if (invite_)
            invite_->merge(*in);
          else
            invite_ = std::move(in);
        }
        notices_.push_back({e.text, wall_now + kNoticeSeconds});
        break;
    }
  }
  if (tutorial_) checkTutorial();
  std::erase_if(notices_, [wall_now](const auto& n) { return n.second < wall_now; });
  if (notices_.size() > 3) notices_.erase(notices_.begin(), notices_.end() - 3);
}

void ClientApp::report() const {
  const auto all = session_.tasks();
  const int me = session_.localFighter();
  const auto& tasks = all[static_cast<std::size_t>(me)];
  const auto& theirs = all[static_cast<std::size_t>(1 - me)];
  const OrbitAngles& a = camera_.angles();
  const MatchState& s = session_.current();
  std::printf(
      "script frame=%u left=%s right=%s rail=%g crouch=%g crouch_pos=%.3f yaw=%.1f pitch=%.1f distance=%.2f view=%s speed=%.2f "
      "paused=%d help=%d "
      "overlay=%d muted=%d score=%d:%d result=%s opponent_left=%s opponent_right=%s watching=%d fullscreen=%d window=%ux%u%s%s\n",
      s.frame, taskWord(tasks[0]).c_str(), taskWord(tasks[1]).c_str(), controls_.rail(), controls_.crouch(),
      s.fighters[static_cast<std::size_t>(me)].crouch_pos, a.yaw * 180 / std::numbers::pi, a.pitch * 180 / std::numbers::pi,
      a.distance, viewName(camera_.view()), session_.gameSpeed(), session_.paused() ? 1 : 0, controls_.ui().help ? 1 : 0,
      controls_.ui().overlay ? 1 : 0, controls_.ui().muted ? 1 : 0, s.fighters[static_cast<std::size_t>(me)].score,
      s.fighters[static_cast<std::size_t>(1 - me)].score, resultName(s.result), taskWord(theirs[0]).c_str(),
      taskWord(theirs[1]).c_str(), session_.status().spectators, fullscreen_ ? 1 : 0, window_.getSize().x, window_.getSize().y,
      mode_ ? mode_->reportFields().c_str() : "", reportExtras().c_str());
  std::fflush(stdout);
}

std::string ClientApp::reportExtras() const {
  // The summary's, the tutorial's and the invitation's fields, at the end of the line (so
  // scripts that count report lines or read the fields before them see nothing new).
  const int me = session_.localFighter();
  const auto under = [](std::string t) {
    std::replace(t.begin(), t.end(), ' ', '_');
    return t;
  };
  const auto at = [](const std::string& name, float x, float y, float w, float h) {
    return name + "@" + std::to_string(int(x + w / 2)) + "," + std::to_string(int(y + h / 2));
  };
  std::string out;
  if (summary_) {
    // Its state and where its buttons are, so a script can click them.
    std::string buttons;
    if (summaryShows())
      for (const SummaryButton& b : summary_->buttons(controls_.viewport(), hardestHits().size()))
        buttons += (buttons.empty() ? "" : ";") + at(b.name, b.x, b.y, b.w, b.h);
    out += " summary=" + std::to_string(summaryShows() ? 1 : 0) + " summary_hits=" + std::to_string(tally_.hits().size()) +
           " summary_points=" + std::to_string(tally_.points(me)) + ":" + std::to_string(tally_.points(1 - me)) +
           " summary_strongest=" + std::to_string(tally_.strongest() ? tally_.strongest()->points : 0) +
           " summary_naming=" + std::to_string(summary_->naming() ? 1 : 0) +
           " summary_buttons=" + (buttons.empty() ? "-" : buttons);
  }
  if (tutorial_) {
    const auto& steps = Tutorial::steps();
    out += " tutorial_step=" + std::to_string(std::min(tutorial_->step() + 1, steps.size())) +
           " tutorial_of=" + std::to_string(steps.size()) +
           " tutorial_name=" + (tutorial_->done() ? std::string("done") : steps[tutorial_->step()].name) +
           " tutorial_done=" + (tutorial_->done() ? "1" : "0");
  }
  if (invite_) {
    // What the Copy buttons copy, where they are, and what the clipboard holds now.
    std::string commands, buttons;
    for (const InviteButton& b : inviteButtons(*invite_, controls_.viewport().width, controls_.viewport().height)) {
      commands += (commands.empty() ? "" : ";") + under(invite_->commands[b.command]);
      buttons += (buttons.empty() ? "" : ";") + at("copy" + std::to_string(b.command + 1), b.x, b.y, b.w, b.h);
    }
    const std::string clip = sf::Clipboard::getString().toAnsiString();
    out += " invite=" + std::to_string(inviteShows() ? 1 : 0) + " invite_commands=" + commands + " invite_buttons=" + buttons +
           " clipboard=" + (clip.empty() ? "-" : under(clip));
  }
  return out;
}

void ClientApp::runCommand(const ScriptCommand& c) {
  switch (c.kind) {
    case ScriptCommand::Kind::Report: report(); return;
    case ScriptCommand::Kind::Quit: controls_.ui().quit = true; return;
    case ScriptCommand::Kind::Wait: return;  // runScript held the script until it was over
    case ScriptCommand::Kind::Screenshot:
      render();
      if (!screenshot(c.path)) failed_ = true;
      return;
    case ScriptCommand::Kind::Click:
      if (!aimClick(c, camera_, controls_.viewport(), picker_).visible)
        std::fprintf(stderr, "kumite: script line %d: %s is hidden from the camera; clicking its centre\n", c.line,
                     targetName(c.target));
      break;
    default: break;
  }
  for (const InputEvent& e : scriptInput(c, camera_, controls_.viewport(), picker_)) input(e);
}

void ClientApp::advanceScriptClock(double idle_frames) {
  idle_frames_ += idle_frames;
  const auto clock = static_cast<std::uint32_t>(session_.current().frame + static_cast<std::uint32_t>(idle_frames_));
  script_clock_ = std::max(script_clock_, mode_ ? mode_->scriptClock(clock) : clock);
}

void ClientApp::runScript() {
  while (next_command_ < script_.size() && script_[next_command_].frame <= script_clock_ && !controls_.ui().quit) {
    const ScriptCommand& c = script_[next_command_];
    if (c.kind == ScriptCommand::Kind::Wait && !(invite_ && invite_->hasCode())) return;  // "wait invite": not yet
    runCommand(script_[next_command_++]);
  }
}

bool ClientApp::screenshot(const std::string& path) {
  if (saveScreenshot(window_, path)) return true;
  std::fprintf(stderr, "kumite: cannot write the screenshot %s\n", path.c_str());
  return false;
}

void ClientApp::keyScreenshot() {
  controls_.ui().screenshot = false;
  const std::string path = screenshotPath(screenshotFolder(), std::time(nullptr)).string();
  // The notice stays long enough to read the path; stdout gets it too, for scripts.
  if (screenshot(path)) {
    notices_.push_back({"screenshot saved to " + path, wall_ + 4});
    std::printf("screenshot %s\n", path.c_str());
    std::fflush(stdout);
  }
}

void ClientApp::render() {
  window_.setActive(true);
  const Viewport vp = controls_.viewport();
  const int me = session_.localFighter();
  const auto tasks = session_.tasks();
  const MatchState& cur = session_.current();
  const SessionStatus status = session_.status();
  const std::uint32_t glow_frames = framesForWallTime(kHitGlowSeconds, session_.gameSpeed(), model_.paper.dt);
  BoneGlows glows = boneGlows(model_, cur, tasks, me, glow_frames);
  if (status.spectating) {
    // A spectator sees both players' highlights: the other side's, merged (the stronger glow wins).
    const BoneGlows other = boneGlows(model_, cur, tasks, 1 - me, glow_frames);
    for (std::size_t f = 0; f < 2; ++f)
      for (std::size_t b = 0; b < glows[f].size() && b < other[f].size(); ++b) glows[f][b] = std::max(glows[f][b], other[f][b]);
  }

  SceneInput scene{view_, me, camera_, vp, palette_, glows, {}, effects_, std::nullopt, {}};
  for (int f = 0; f < 2; ++f) {
    if (f != me && !status.spectating) continue;  // a player sees only its own move targets
    for (int h = 0; h < 2; ++h) {
      const Task& t = tasks[static_cast<std::size_t>(f)][static_cast<std::size_t>(h)];
      if (t.kind == TaskKind::Move) scene.move_lines.push_back({view_.handPosition(f, h), t.position});
      if (t.kind == TaskKind::Punch && t.path.curved()) {
        const WorldPath path = worldPath(view_, f, t.path);
        scene.paths.push_back({std::vector<Eigen::Vector3d>(path.begin(), path.end()), true});
      }
    }
  }
  if (const auto& d = controls_.drag(); d && d->grabbed && d->trail.size() > 1) scene.paths.push_back({d->trail, false});
  if (const auto& d = controls_.drag(); d && (d->moved || !d->grabbed))
    scene.move_lines.push_back({view_.handPosition(me, d->hand), d->target});
  if (mouse_.x() >= 0 && !controls_.drag()) {
    const Pick p = picker_.pickAt(camera_, vp, mouse_);
    if (p.kind == PickKind::OwnHand) scene.hover = {me, p.bone};
    if (p.kind == PickKind::OpponentHead || p.kind == PickKind::OpponentChest) scene.hover = {1 - me, p.bone};
  }
  renderer_->draw(scene);

  if (!options_.hud) return;
  HudInput hud(vp, palette_, cur);
  hud.local = me;
  hud.score_rules = model_.score;
  hud.round_label = round_label_;
  hud.opponent_name = opponent_name_;
  hud.local_tasks = tasks[static_cast<std::size_t>(me)];
  hud.game_speed = session_.gameSpeed();
  hud.paused = session_.paused();
  hud.help = controls_.ui().help;
  hud.overlay = controls_.ui().overlay;
  hud.muted = controls_.ui().muted;
  hud.sound = sounds_.available();
  hud.swap_buttons = options_.swap_buttons;
  hud.status = status;
  hud.tasks = tasks;
  hud.timing = timing_;
  hud.flash = effects_.flash();
  for (const Popup& p : effects_.popups())
    if (const auto px = camera_.project(p.anchor + Eigen::Vector3d(0, 0, p.rise()), vp))
      hud.popups.push_back({*px, p.points, p.colour, p.alpha()});
  for (const auto& n : notices_) hud.notices.push_back(n.first);
  hud.network = hud.status.input_delay > 0 || hud.status.rtt_ms > 0;  // only peers have either
  hud.desync_corrected = wall_ < desync_warning_until_;
  const bool summary = summaryShows();
  hud.summary = summary;
  window_.pushGLStates();
  window_.setView(sf::View(sf::FloatRect(0, 0, float(vp.width), float(vp.height))));
  hud_.draw(window_, hud);
  if (summary) drawSummary();
  if (tutorial_ && !summary) drawTutorial();
  if (inviteShows()) drawInvite();
  if (mode_) mode_->draw(window_, vp);
  window_.popGLStates();
}

void ClientApp::pollWindow(bool player_input) {
  sf::Event ev;
  while (window_.pollEvent(ev)) {
    const auto e = fromSfml(ev);
    if (!e) continue;
    // Deterministic runs take only window events: a stray mouse over the window must not
    // change a test's result.
    if (player_input || e->kind == InputKind::Closed || e->kind == InputKind::Resized) input(*e);
  }
}

int ClientApp::play(const std::function<bool()>& done) {
  advanceScriptClock(0);
  sf::Clock clock;
  while (window_.isOpen() && !controls_.ui().quit) {
    if (done && done()) {
      refreshView(1);
      if (!options_.screenshot.empty()) {
        render();
        if (!screenshot(options_.screenshot)) failed_ = true;
        window_.display();
      }
      break;
    }
    const double dt = std::min(kMaxFrameSeconds, double(clock.restart().asSeconds()));
    wall_ += dt;
    pollWindow(true);
    runScript();
    controls_.update(dt);
    if (mode_) mode_->tick(dt);
    const bool still = session_.paused() || session_.current().result != MatchResult::Running;
    session_.update(dt);
    advanceScriptClock(still ? dt * session_.gameSpeed() / model_.paper.dt : 0);
    drainSessionEvents(wall_);
    effects_.update(dt);
    refreshView(session_.blend());
    render();
    if (controls_.ui().screenshot) keyScreenshot();
    window_.display();
    timing_.frame_ms += (dt * 1000 - timing_.frame_ms) * 0.1;
    // Where vsync does nothing (Xvfb, some drivers), do not spin a core at thousands of fps.
    const double busy = clock.getElapsedTime().asSeconds();
    if (busy < 0.004) sf::sleep(sf::seconds(float(0.004 - busy)));
  }
  saveSettings();
  return failed_ ? 1 : 0;
}

int ClientApp::runFrames(long long frames) {
  if (!stepper_ && !mode_) throw std::logic_error("runFrames needs a LocalSession or a mode that drives the match");
  advanceScriptClock(0);
  for (long long i = 0;; ++i) {
    pollWindow(false);
    refreshView(1);
    runScript();
    if (controls_.ui().quit || i >= frames) break;
    // Each frame stands for the wall time it takes at the game speed, so held keys and
    // effects behave as they would in play.
    const double dt = model_.paper.dt / std::max(0.01, session_.gameSpeed());
    wall_ += dt;
    controls_.update(dt);
    if (mode_ && mode_->drive(dt)) {
      // the mode moved the match (a replay)
    } else if (stepper_ && !session_.paused() && session_.current().result == MatchResult::Running) {
      stepper_->stepBlocking();
    } else {
      idle_frames_ += 1;
    }
    advanceScriptClock(0);
    drainSessionEvents(wall_);
    effects_.update(dt);
    if (controls_.ui().screenshot) {
      render();
      keyScreenshot();
    }
  }
  refreshView(1);
  if (!options_.screenshot.empty()) {
    render();
    if (!screenshot(options_.screenshot)) failed_ = true;
    window_.display();
  }
  return failed_ ? 1 : 0;
}

}  // namespace kumite::client
