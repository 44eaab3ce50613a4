#pragma once
// Draws the 3D scene with legacy fixed-function OpenGL (modest geometry: Xvfb renders it in
// software): sky, floor, the fighters' collision capsules lit by two lights, their planar
// shadows on the floor (depth cues for the punch distance), highlights, Move lines, curved
// punches' paths and sparks.
// The caller makes the window's GL context current; SFML draws the HUD afterwards.

#include <optional>
#include <vector>

#include "client/camera.h"
#include "client/capsule_mesh.h"
#include "client/effects.h"
#include "client/highlights.h"
#include "client/palette.h"
#include "kumite/sim/world.h"

namespace kumite::client {

/// A yellow line from a hand to its Move target.
struct MoveLine {
  Eigen::Vector3d from, to;
};

/// A polyline drawn over the scene: a curved punch's path (punch colour) or the path being
/// drawn by a drag (move colour).
struct PathLine {
  std::vector<Eigen::Vector3d> points;
  bool punch = true;  ///< a curved punch's path (else the drag's trail)
};

/// Everything one drawn frame shows.
struct SceneInput {
  const World& world;  ///< loaded with the pose to draw
  int local = 0;       ///< the player's fighter
  const Camera& camera;
  Viewport viewport;
  const Palette& palette;
  const BoneGlows& glows;
  std::vector<MoveLine> move_lines;
  const Effects& effects;
  std::optional<std::pair<int, int>> hover;  ///< (fighter, bone) under the mouse, drawn lighter
  std::vector<PathLine> paths;               ///< curved punches' paths and the path being drawn
};

/// The GL drawing of the scene.
class SceneRenderer {
 public:
  /// `stencil`: the context has a stencil buffer (shadows then darken each pixel once).
  explicit SceneRenderer(bool stencil) : stencil_(stencil) {}
  /// Draws `in` into the current GL context, clearing it first.
  void draw(const SceneInput& in);

 private:
  void drawSky(const Palette& p) const;
  void drawFloor(const Palette& p) const;
  void drawRails(const SceneInput& in);
  void drawFighters(const SceneInput& in, bool shadow);
  void drawMesh(const Mesh& m) const;
  void drawOverlays(const SceneInput& in) const;

  bool stencil_;
  Mesh mesh_;  // reused between capsules
};

}  // namespace kumite::client
