#include "client/client_app.h"

#include <SFML/System/Clock.hpp>
#include <SFML/System/Err.hpp>
#include <SFML/System/Sleep.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <sstream>

#include "client/highlights.h"
#include "client/interpolate.h"
#include "client/screenshot.h"
#include "client/script_input.h"
#include "client/settings_file.h"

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
    case TaskKind::Punch: return t.target == HitTarget::Head ? "punch:head" : "punch:chest";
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

void ClientApp::drainSessionEvents(double wall_now) {
  const MatchState& cur = session_.current();
  if (cur.frame < last_frame_) effects_.clear();  // a new match
  last_frame_ = cur.frame;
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
        break;
      }
      case SessionEvent::Kind::MatchOver: break;  // the HUD reads the result from the state
      case SessionEvent::Kind::DesyncDetected:
        notices_.push_back({"desync at frame " + std::to_string(e.frame) + ": " + e.text, wall_now + kNoticeSeconds});
        break;
      case SessionEvent::Kind::DesyncCorrected:
        notices_.push_back({"desync corrected: " + e.text, wall_now + kNoticeSeconds});
        desync_warning_until_ = wall_now + kNoticeSeconds;
        break;
      case SessionEvent::Kind::PeerLost: notices_.push_back({"opponent lost: " + e.text, wall_now + 3600}); break;
      case SessionEvent::Kind::Message: notices_.push_back({e.text, wall_now + kNoticeSeconds}); break;
    }
  }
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
      "script frame=%u left=%s right=%s rail=%g yaw=%.1f pitch=%.1f distance=%.2f view=%s speed=%.2f paused=%d help=%d "
      "overlay=%d muted=%d score=%d:%d result=%s opponent_left=%s opponent_right=%s watching=%d fullscreen=%d window=%ux%u%s\n",
      s.frame, taskWord(tasks[0]).c_str(), taskWord(tasks[1]).c_str(), controls_.rail(), a.yaw * 180 / std::numbers::pi,
      a.pitch * 180 / std::numbers::pi, a.distance, viewName(camera_.view()), session_.gameSpeed(), session_.paused() ? 1 : 0,
      controls_.ui().help ? 1 : 0, controls_.ui().overlay ? 1 : 0, controls_.ui().muted ? 1 : 0,
      s.fighters[static_cast<std::size_t>(me)].score, s.fighters[static_cast<std::size_t>(1 - me)].score, resultName(s.result),
      taskWord(theirs[0]).c_str(), taskWord(theirs[1]).c_str(), session_.status().spectators, fullscreen_ ? 1 : 0,
      window_.getSize().x, window_.getSize().y, mode_ ? mode_->reportFields().c_str() : "");
  std::fflush(stdout);
}

void ClientApp::runCommand(const ScriptCommand& c) {
  switch (c.kind) {
    case ScriptCommand::Kind::Report: report(); return;
    case ScriptCommand::Kind::Quit: controls_.ui().quit = true; return;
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
  while (next_command_ < script_.size() && script_[next_command_].frame <= script_clock_ && !controls_.ui().quit)
    runCommand(script_[next_command_++]);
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

  SceneInput scene{view_, me, camera_, vp, palette_, glows, {}, effects_, std::nullopt};
  for (int f = 0; f < 2; ++f) {
    if (f != me && !status.spectating) continue;  // a player sees only its own move targets
    for (int h = 0; h < 2; ++h) {
      const Task& t = tasks[static_cast<std::size_t>(f)][static_cast<std::size_t>(h)];
      if (t.kind == TaskKind::Move) scene.move_lines.push_back({view_.handPosition(f, h), t.position});
    }
  }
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
  hud.points_to_win = model_.score.points_to_win;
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
  window_.pushGLStates();
  window_.setView(sf::View(sf::FloatRect(0, 0, float(vp.width), float(vp.height))));
  hud_.draw(window_, hud);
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
