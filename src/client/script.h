#pragma once
// Synthetic input for tests and demos (--script FILE). One command per line, run when the
// script clock reaches the frame given, in file order within a frame. The script clock is
// the match's frame plus the frames that passed (at the game speed) while the match stood
// still, paused or over, so a script can press Esc and later resume, or act after the end;
// it never goes back (a restart reruns nothing). Commands:
//
//   frame N click left|right head|chest [shift]   click the opponent's head or chest (the
//                                                  visible point nearest its centre, projected
//                                                  with the camera of that moment)
//   frame N click left|right hand left|right       click the opponent's left or right hand
//   frame N click left|right own left|right        click one of your own hands
//   frame N click left|right X Y [shift]           click at window pixel (X, Y)
//   frame N drag left|right DX DY DZ               drag your own hand by (DX, DY, DZ) metres in
//                                                  your fighter's frame (x towards the opponent,
//                                                  y to your left, z up)
//   frame N drag left|right DX DY DZ to head|chest the same drag, then on to the opponent's
//                                                  head or chest and released there: a curved
//                                                  punch along that path
//   frame N key NAME down|up                       e.g. "key W down", "key Esc up"
//   frame N press NAME                             key down then up
//   frame N wheel STEPS                            mouse wheel
//   frame N report                                 print one line to stdout: "script frame=F left=T
//                                                  right=T rail=R yaw=DEG pitch=DEG distance=M view=V
//                                                  speed=X paused=0|1 help=0|1 overlay=0|1 muted=0|1
//                                                  score=MINE:THEIRS result=R opponent_left=T
//                                                  opponent_right=T watching=N", T being guard,
//                                                  punch:head, punch:chest, curve:head, curve:chest
//                                                  (a curved punch) or move:X,Y,Z (the
//                                                  opponent's as its HUD shows them; N spectators)
//   frame N screenshot FILE                        write the window to FILE (PNG)
//   frame N wait invite                            hold the rest of the script until the host's window
//                                                  shows a match code to tell the friend (the script
//                                                  clock stands still before a network match starts)
//   frame N quit                                   end the run
//
// Blank lines and '#' comments are ignored. Key names: A-Z, 0-9, F1-F15, Esc, Space, Enter,
// Up, Down, Left, Right, Tab, Shift, Home, End, Backspace, ',', '.', + (or Plus), - (or Minus).

#include <Eigen/Core>
#include <SFML/Window/Keyboard.hpp>
#include <SFML/Window/Mouse.hpp>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace kumite::client {

/// A script that cannot be read or has a bad line; what() is "FILE:LINE: problem".
class ScriptError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a click in a script aims at.
enum class ClickTarget { Head, Chest, OpponentHand, OwnHand, Pixel };

/// One script line.
struct ScriptCommand {
  /// The kind of command.
  enum class Kind { Click, Drag, Key, Wheel, Report, Screenshot, Wait, Quit };
  Kind kind = Kind::Report;
  std::uint32_t frame = 0;
  int line = 0;                                      ///< line number in the file, for messages
  sf::Mouse::Button button = sf::Mouse::Left;        ///< Click
  ClickTarget target = ClickTarget::Head;            ///< Click; Drag with to_target: where it is released
  bool to_target = false;                            ///< Drag: released on `target` (a curved punch)
  int hand = 0;                                      ///< Click on a hand, Drag: 0 left, 1 right
  int x = 0, y = 0;                                  ///< Click at a pixel
  bool shift = false;                                ///< Click
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< Drag, m in the fighter's frame
  sf::Keyboard::Key key = sf::Keyboard::Unknown;     ///< Key
  bool down = true;                                  ///< Key: down or up
  bool press = false;                                ///< Key: down and up ("press")
  float wheel = 0;                                   ///< Wheel
  std::string path;                                  ///< Screenshot; Wait: what for ("invite")
};

/// Parses script text; `name` prefixes error messages. Commands come back sorted by frame,
/// keeping file order within a frame.
std::vector<ScriptCommand> parseScript(const std::string& text, const std::string& name);
/// Reads and parses a script file.
std::vector<ScriptCommand> loadScript(const std::filesystem::path& path);
/// The commands of `all` from frame `start` on, renumbered so that `start` is frame 0
/// (--script-start: the main menu ran the frames before, and hands the rest to the mode).
std::vector<ScriptCommand> scriptFrom(const std::vector<ScriptCommand>& all, std::uint32_t start);

}  // namespace kumite::client
