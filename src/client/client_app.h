#pragma once
// The game window: one loop that turns input into commands, lets the session run, and draws
// the interpolated scene and the HUD at display rate. The session simulates at game speed and
// plans on its own threads, so a slow planner never freezes the window.
//
// Two ways to run: play() in real time (the game), and runFrames() stepping the session
// frame by frame with LocalSession::stepBlocking (tests, screenshots: the same frames every
// run). A --script runs in either, its commands firing when the match reaches their frame.

#include <SFML/Graphics/RenderWindow.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "client/camera.h"
#include "client/client_options.h"
#include "client/controls.h"
#include "client/effects.h"
#include "client/hit_sound.h"
#include "client/hud.h"
#include "client/invite.h"
#include "client/match_summary.h"
#include "client/match_tally.h"
#include "client/palette.h"
#include "client/picking.h"
#include "client/scene_renderer.h"
#include "client/script.h"
#include "client/tutorial.h"
#include "client/window_mode.h"
#include "kumite/game/local_session.h"

namespace kumite::client {

/// The window and everything drawn in it.
class ClientApp {
 public:
  /// Opens the window for `session` (the display must be available). `stepper` is the same
  /// session when it can be stepped deterministically (runFrames), else null. `sounds` is
  /// made before the session starts its threads (it briefly silences stderr while it looks
  /// for an audio device).
  ClientApp(Session& session, LocalSession* stepper, HitSounds& sounds, const ClientOptions& options,
            std::vector<ScriptCommand> script, std::string opponent_name);
  ~ClientApp();
  ClientApp(const ClientApp&) = delete;
  ClientApp& operator=(const ClientApp&) = delete;

  /// Plays in real time until the window closes, the player quits or `done` (if given) says
  /// so, in which case the --screenshot is written first; returns the exit code.
  int play(const std::function<bool()>& done = {});
  /// Steps `frames` frames deterministically (paused or finished frames count without
  /// stepping), runs the script, writes the --screenshot; returns the exit code.
  int runFrames(long long frames);
  /// Adds a mode (replay timeline, instant replay; it outlives the window), or none.
  void setMode(WindowMode* mode) { mode_ = mode; }
  /// Shows the match summary when a match ends, with what `hooks` allow (without this call:
  /// the plain result screen, as a replay's end shows).
  void setSummary(SummaryHooks hooks);
  /// Replaces the HUD's "first to N" (practice says that nothing ends the round).
  void setRoundLabel(std::string label) { round_label_ = std::move(label); }
  /// Runs `tutorial` (which outlives the window) over the match: its panel shows the step, and
  /// each frame it checks whether the step was done.
  void setTutorial(Tutorial* tutorial) { tutorial_ = tutorial; }
  /// True when the window ended because the player chose Menu on the match summary.
  bool menuChosen() const { return menu_chosen_; }
  /// The script clock the window reached (see script.h), in this run's script frames.
  std::uint32_t scriptClock() const { return script_clock_; }

 private:
  void openWindow(bool fullscreen);  // (re)creates the window: at start and on F11
  void input(const InputEvent& original);
  void saveSettings() const;  // what the player changed in the window, to the settings file
  void refreshView(double blend);
  void drainSessionEvents(double wall_now);
  void runScript();
  void advanceScriptClock(double idle_frames);
  void runCommand(const ScriptCommand& c);
  void report() const;
  std::string reportExtras() const;
  void render();
  void pollWindow(bool player_input);
  bool screenshot(const std::string& path);
  void keyScreenshot();  // F12: a timestamped PNG in the pictures folder
  bool summaryShows() const;
  bool summaryInput(const InputEvent& e);  // true if the summary took it
  void drawSummary();
  std::vector<Hit> hardestHits() const;
  void checkTutorial();
  bool inviteShows() const;
  bool inviteInput(const InputEvent& e);  // true if a Copy button took it
  void drawInvite();
  void drawTutorial();

  Session& session_;
  LocalSession* stepper_;
  WindowMode* mode_ = nullptr;
  const Model& model_;
  ClientOptions options_;
  Palette palette_;
  std::vector<ScriptCommand> script_;
  std::size_t next_command_ = 0;
  std::string opponent_name_;

  sf::RenderWindow window_;
  World view_;  // holds the pose on screen: drawing and picking both read it
  Camera camera_;
  Picker picker_;
  Controls controls_;
  std::unique_ptr<SceneRenderer> renderer_;
  Hud hud_;
  Effects effects_;
  BlockWatch blocks_;  ///< which fists were blocked since the last drawn frame
  HitSounds& sounds_;
  FrameTiming timing_;
  Eigen::Vector2d mouse_ = Eigen::Vector2d(-1, -1);
  std::uint32_t last_frame_ = 0;
  std::vector<std::pair<std::string, double>> notices_;  // text, wall time it expires
  double wall_ = 0;                                      // wall seconds since start (deterministic runs: game frames / speed)
  double idle_frames_ = 0;                               // frames of time passed while the match stood still
  std::uint32_t script_clock_ = 0;                       // see script.h
  bool failed_ = false;
  bool fullscreen_ = false;
  double desync_warning_until_ = -1;       // wall time the "desync corrected" warning shows until
  std::unique_ptr<MatchSummary> summary_;  // null: no summary (a replay's window)
  MatchTally tally_;
  std::int64_t ended_frame_ = -1;  // the frame the match ended at (-1: not over)
  bool menu_chosen_ = false;       // Menu on the match summary ended the window
  int restarts_seen_ = 0;
  std::string round_label_;
  Tutorial* tutorial_ = nullptr;
  std::optional<Invite> invite_;    // what the host tells a friend (host windows, until the friend is in)
  std::vector<Hit> tutorial_hits_;  // hits since the tutorial last looked
  WindowSize windowed_size_;        // the size the window has (or will have again) out of fullscreen
};

}  // namespace kumite::client
