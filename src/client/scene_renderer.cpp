#include "client/scene_renderer.h"

#include <SFML/OpenGL.hpp>
#include <algorithm>
#include <cmath>

namespace kumite::client {
namespace {

// Direction towards the key light (world, unit-ish): above, in front of the default camera.
const Eigen::Vector3d kKeyLight(0.35, -0.55, 1.0);
// Shadows fall almost straight down, whatever the key light does: the fighters stand a metre
// above the floor, and a shadow right under each one shows where it is and how far apart
// the two are, which slanted shadows off to one side would not.
const Eigen::Vector3d kShadowLight(0.06, -0.1, 1.0);
const Rgb kPost{58, 60, 68};
constexpr double kFloorHalf = 6.0, kTile = 0.5;

void colour(const Rgb& c, double scale = 1, double alpha = 1) {
  glColor4d(std::min(1.0, c.r / 255.0 * scale), std::min(1.0, c.g / 255.0 * scale), std::min(1.0, c.b / 255.0 * scale), alpha);
}

void setLights() {
  const GLfloat key[] = {static_cast<GLfloat>(kKeyLight.x()), static_cast<GLfloat>(kKeyLight.y()),
                         static_cast<GLfloat>(kKeyLight.z()), 0};
  const GLfloat fill[] = {-0.6f, 0.8f, 0.35f, 0};
  const GLfloat key_diffuse[] = {0.85f, 0.84f, 0.80f, 1}, fill_diffuse[] = {0.30f, 0.32f, 0.38f, 1};
  const GLfloat black[] = {0, 0, 0, 1}, ambient[] = {0.30f, 0.30f, 0.32f, 1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_POSITION, key);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, key_diffuse);
  glLightfv(GL_LIGHT0, GL_AMBIENT, black);
  glLightfv(GL_LIGHT0, GL_SPECULAR, black);  // no highlights: colours stay what the HUD means
  glLightfv(GL_LIGHT1, GL_POSITION, fill);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
  glLightfv(GL_LIGHT1, GL_AMBIENT, black);
  glLightfv(GL_LIGHT1, GL_SPECULAR, black);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
}

// Flattens geometry onto the floor (z = 1 mm) along kShadowLight.
Eigen::Matrix4d shadowMatrix() {
  const Eigen::Vector3d l = kShadowLight;
  Eigen::Matrix4d s = Eigen::Matrix4d::Identity();
  s(0, 2) = -l.x() / l.z();
  s(1, 2) = -l.y() / l.z();
  s(2, 2) = 0;
  s(2, 3) = 0.001;
  return s;
}

}  // namespace

void SceneRenderer::draw(const SceneInput& in) {
  glViewport(0, 0, in.viewport.width, in.viewport.height);
  glClearColor(0, 0, 0, 1);
  glClearDepth(1);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glDisable(GL_TEXTURE_2D);
  glDisable(GL_SCISSOR_TEST);
  drawSky(in.palette);

  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(in.camera.projectionMatrix(in.viewport).data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(in.camera.viewMatrix().data());
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glEnable(GL_NORMALIZE);
  setLights();
  glEnable(GL_LIGHTING);
  drawFloor(in.palette);
  drawRails(in);
  drawFighters(in, true);
  drawFighters(in, false);
  drawOverlays(in);
}

void SceneRenderer::drawSky(const Palette& p) const {
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_LIGHTING);
  glDisable(GL_CULL_FACE);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glBegin(GL_QUADS);
  colour(p.sky_bottom);
  glVertex2d(-1, -1);
  glVertex2d(1, -1);
  colour(p.sky_top);
  glVertex2d(1, 1);
  glVertex2d(-1, 1);
  glEnd();
}

void SceneRenderer::drawFloor(const Palette& p) const {
  glNormal3d(0, 0, 1);
  glBegin(GL_QUADS);
  const int n = static_cast<int>(2 * kFloorHalf / kTile);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -kFloorHalf + i * kTile, y = -kFloorHalf + j * kTile;
      // Tiles fade into the distance so the floor's edge does not cut the sky.
      const double r = std::hypot(x + kTile / 2, y + kTile / 2) / kFloorHalf;
      const double fade = std::clamp(1.15 - r, 0.25, 1.0);
      colour((i + j) % 2 ? p.floor_dark : p.floor_light, fade);
      glVertex3d(x, y, 0);
      glVertex3d(x + kTile, y, 0);
      glVertex3d(x + kTile, y + kTile, 0);
      glVertex3d(x, y + kTile, 0);
    }
  glEnd();
}

void SceneRenderer::drawRails(const SceneInput& in) {
  // Each fighter's rail as a groove in the floor, and the post its pelvis rides on: not a
  // collision shape (clicks pass through it), it shows the W/S rail and grounds the
  // upper-body fighters. Drawn unlit-dark so it never competes with the HUD colours.
  const Rail& rail = in.world.model().rail;
  glDisable(GL_LIGHTING);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(-1, -1);
  for (int f = 0; f < 2; ++f) {
    const Eigen::Isometry3d frame = in.world.fighterFrame(f);
    const Eigen::Vector3d a = frame * Eigen::Vector3d(rail.lower - 0.05, 0, 0),
                          b = frame * Eigen::Vector3d(rail.upper + 0.05, 0, 0);
    const Eigen::Vector3d side = frame.linear() * Eigen::Vector3d(0, 0.035, 0);
    colour(kPost, 0.8);
    glBegin(GL_QUADS);
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d(a - side), Eigen::Vector3d(b - side), Eigen::Vector3d(b + side), Eigen::Vector3d(a + side)})
      glVertex3d(p.x(), p.y(), 0);
    glEnd();
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glEnable(GL_LIGHTING);
  const int pelvis = in.world.model().pelvis;
  for (int f = 0; f < 2; ++f) {
    const Capsule hips = in.world.boneCapsule(f, pelvis);
    Eigen::Vector3d top = 0.5 * (hips.a + hips.b);
    const Eigen::Vector3d foot(top.x(), top.y(), 0);
    mesh_ = Mesh{};
    appendCapsule(mesh_, {foot, top, 0.035}, 10, 1);
    colour(kPost);
    drawMesh(mesh_);
  }
}

void SceneRenderer::drawMesh(const Mesh& m) const {
  glDisableClientState(GL_COLOR_ARRAY);  // whatever SFML left on
  glDisableClientState(GL_TEXTURE_COORD_ARRAY);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, m.positions.data());
  glNormalPointer(GL_FLOAT, 0, m.normals.data());
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(m.indices.size()), GL_UNSIGNED_INT, m.indices.data());
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
}

void SceneRenderer::drawFighters(const SceneInput& in, bool shadow) {
  const Model& model = in.world.model();
  if (shadow) {
    // Flattened, dark, translucent; the stencil lets each floor pixel darken once where the
    // shadows of several capsules overlap.
    glDisable(GL_LIGHTING);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    if (stencil_) {
      glEnable(GL_STENCIL_TEST);
      glStencilFunc(GL_EQUAL, 0, 0xff);
      glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    }
    glDisable(GL_CULL_FACE);
    glPushMatrix();
    glMultMatrixd(shadowMatrix().data());
    glColor4d(0, 0, 0, 0.38);
    mesh_ = Mesh{};
    for (int f = 0; f < 2; ++f)
      for (int b = 0; b < static_cast<int>(model.bones.size()); ++b) appendCapsule(mesh_, in.world.boneCapsule(f, b), 10, 2);
    drawMesh(mesh_);
    glPopMatrix();
    glDisable(GL_STENCIL_TEST);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glEnable(GL_CULL_FACE);
    glEnable(GL_LIGHTING);
    return;
  }
  for (int f = 0; f < 2; ++f) {
    const Rgb base = f == in.local ? in.palette.player : in.palette.opponent;
    for (int b = 0; b < static_cast<int>(model.bones.size()); ++b) {
      const Glow g = in.glows[static_cast<std::size_t>(f)].empty()
                         ? Glow::None
                         : in.glows[static_cast<std::size_t>(f)][static_cast<std::size_t>(b)];
      Rgb c = g == Glow::Hit ? in.palette.hit : g == Glow::Punch ? in.palette.punch : base;
      // Under the mouse: lighter, so the player sees what a click would pick (highlights keep
      // their exact colour).
      if (g == Glow::None && in.hover && in.hover->first == f && in.hover->second == b) c = lighter(c, 0.35);
      mesh_ = Mesh{};
      appendCapsule(mesh_, in.world.boneCapsule(f, b));
      // Highlights also glow a little by themselves, so they read as signals even in shadow.
      if (g != Glow::None) {
        const GLfloat emit[] = {c.r / 255.f * 0.35f, c.g / 255.f * 0.35f, c.b / 255.f * 0.35f, 1};
        glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, emit);
      }
      colour(c);
      drawMesh(mesh_);
      if (g != Glow::None) {
        const GLfloat none[] = {0, 0, 0, 1};
        glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, none);
      }
    }
  }
}

void SceneRenderer::drawOverlays(const SceneInput& in) const {
  glDisable(GL_LIGHTING);
  glDisable(GL_CULL_FACE);
  // Move lines are HUD: drawn through the bodies so they are never hidden.
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glLineWidth(3);
  for (const MoveLine& l : in.move_lines) {
    colour(in.palette.move);
    glBegin(GL_LINES);
    glVertex3d(l.from.x(), l.from.y(), l.from.z());
    glVertex3d(l.to.x(), l.to.y(), l.to.z());
    glEnd();
    // A small cross at the target, in the plane facing the camera.
    const Eigen::Vector3d fwd = in.camera.forward();
    Eigen::Vector3d s = fwd.cross(Eigen::Vector3d::UnitZ());
    if (s.norm() < 1e-6) s = Eigen::Vector3d::UnitX();
    s = s.normalized() * 0.03;
    const Eigen::Vector3d u = s.cross(fwd).normalized() * 0.03;
    glBegin(GL_LINES);
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(s + u), Eigen::Vector3d(s - u)}) {
      const Eigen::Vector3d a = l.to - d, b = l.to + d;
      glVertex3d(a.x(), a.y(), a.z());
      glVertex3d(b.x(), b.y(), b.z());
    }
    glEnd();
  }
  // A curved punch's path in the punch colour (the paper's HUD: green for a punch under way).
  for (const PathLine& l : in.paths) {
    colour(l.punch ? in.palette.punch : in.palette.move);
    glBegin(GL_LINE_STRIP);
    for (const Eigen::Vector3d& p : l.points) glVertex3d(p.x(), p.y(), p.z());
    glEnd();
  }
  glLineWidth(1);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  // Sparks add light (additive blending), hot near white at first, in the hit colour later.
  glBlendFunc(GL_SRC_ALPHA, GL_ONE);
  glPointSize(float(std::max(3.0, in.viewport.height / 110.0)));
  glBegin(GL_POINTS);
  for (const Particle& p : in.effects.particles()) {
    const double t = std::clamp(p.age / p.life, 0.0, 1.0);
    colour(lighter(p.colour, 0.7 * (1 - t)), 1, 1 - t);
    glVertex3d(p.position.x(), p.position.y(), p.position.z());
  }
  glEnd();
  glPointSize(1);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

}  // namespace kumite::client
