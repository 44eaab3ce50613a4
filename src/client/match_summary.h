#pragma once
// The match summary, shown in the window when a match ends (by points, or at the frame a
// network match was set to stop at): the winner, the points, the hits by target and hand,
// the strongest hit, a chart of both scores over match time, the match's three hardest hits
// to watch again at 1.0x, and the buttons Rematch, Save the record and Menu. It owns its
// layout and the name field of Save; the window carries out what it asks for.

#include <SFML/Graphics/RenderTarget.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "client/camera.h"
#include "client/hud.h"
#include "client/input_event.h"
#include "client/match_tally.h"
#include "client/palette.h"

namespace kumite::client {

/// What the program behind the window lets the summary do.
struct SummaryHooks {
  bool can_rematch = true;  ///< the session can start a new match (local play; a network match cannot)
  /// The match's hardest hits to watch again (the instant replay's; empty: none offered).
  std::function<std::vector<Hit>()> hardest_hits;
  /// Saves the match record under `name` (summaryRecordPath) and returns where; throws
  /// std::runtime_error. Empty: nothing to save.
  std::function<std::filesystem::path(const std::string& name)> save;
};

/// What a click or key on the summary asks of the window.
enum class SummaryAction { None, Rematch, Save, Menu, WatchHit };

/// A button of the summary, in window pixels.
struct SummaryButton {
  std::string name;  ///< rematch, save, menu, hit1..hit3 (script reports use it)
  std::string label;
  SummaryAction action = SummaryAction::None;
  int index = 0;  ///< WatchHit: which hardest hit
  float x = 0, y = 0, w = 0, h = 0;
};

/// What one summary frame shows.
struct SummaryInput {
  /// The parts every frame has; the rest keep their defaults until set.
  SummaryInput(const MatchState& s, const MatchTally& t, const Palette& p) : state(s), tally(t), palette(p) {}

  const MatchState& state;  ///< the final state (score, result)
  const MatchTally& tally;
  const Palette& palette;
  int local = 0;
  std::string names[2] = {"you", "the opponent"};  ///< the fighters' names, fighter 0 first, as the summary says them
  int points_to_win = 100;
  double frame_seconds = 1.0 / 30;
  std::vector<Hit> hardest;  ///< the hardest hits on offer
  bool spectating = false;   ///< this program only watched the match
};

/// The summary's state: the Save name field and the last message.
class MatchSummary {
 public:
  /// A summary with `hooks` (copied).
  explicit MatchSummary(SummaryHooks hooks);

  /// A new match: the name field closes and the message goes.
  void reset();
  /// The buttons for `viewport` and `hardest` hits on offer.
  std::vector<SummaryButton> buttons(const Viewport& viewport, std::size_t hardest) const;
  /// Handles `e` while the summary shows: a click on a button, R (Rematch), N (Save: opens the
  /// name field; there Enter saves, Esc closes it, letters, digits, '-' and Backspace edit),
  /// Q (Menu). `index` receives the hit of WatchHit. True if the summary used the event.
  bool handle(const InputEvent& e, const Viewport& viewport, std::size_t hardest, SummaryAction& action, int& index);
  /// Saves the record under the field's name through the hooks; the message says where (or why not).
  void save();
  /// True while the Save name field is open.
  bool naming() const { return naming_; }
  /// The name field.
  const std::string& name() const { return name_; }
  /// The last message ("saved to ...", "cannot save: ...").
  const std::string& message() const { return message_; }
  /// The hooks.
  const SummaryHooks& hooks() const { return hooks_; }
  /// Draws the summary over the scene (pixel coordinates), with `hud`'s font.
  void draw(sf::RenderTarget& target, const Viewport& viewport, const SummaryInput& in, const Hud& hud) const;

 private:
  SummaryHooks hooks_;
  bool naming_ = false;
  std::string name_;
  std::string message_;
};

/// Where Save puts a record named `name` with `folder` the replays folder: a name with a '/'
/// is a path of its own (".kmr" added when missing); a plain name goes to FOLDER/saved/NAME.kmr,
/// which the folder's rotation of the last matches never removes.
std::filesystem::path summaryRecordPath(const std::string& name, const std::filesystem::path& folder);

}  // namespace kumite::client
