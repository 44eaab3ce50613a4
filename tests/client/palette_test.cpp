// Palettes: the colour-blind palette keeps the HUD's meanings apart under simulated
// deuteranopia and protanopia, where the paper's green/red does not.

#include "client/palette.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace kumite::client;

namespace {

// Machado, Oliveira and Fernandes (2009), severity 1, applied in linear RGB.
using Matrix = std::array<std::array<double, 3>, 3>;
constexpr Matrix kDeuteranopia{
    {{0.367322, 0.860646, -0.227968}, {0.280085, 0.672501, 0.047413}, {-0.011820, 0.042940, 0.968881}}};
constexpr Matrix kProtanopia{{{0.152286, 1.052583, -0.204868}, {0.114503, 0.786281, 0.099216}, {-0.003882, -0.048116, 1.051998}}};

double toLinear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double toSrgb(double l) {
  l = std::clamp(l, 0.0, 1.0);
  return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
}

std::array<double, 3> seen(const Rgb& c, const Matrix* m) {
  const std::array<double, 3> lin{toLinear(c.r / 255.0), toLinear(c.g / 255.0), toLinear(c.b / 255.0)};
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i) {
    double v = lin[std::size_t(i)];
    if (m) {
      v = 0;
      for (int j = 0; j < 3; ++j) v += (*m)[std::size_t(i)][std::size_t(j)] * lin[std::size_t(j)];
    }
    out[std::size_t(i)] = 255 * toSrgb(v);
  }
  return out;
}

double apart(const Rgb& a, const Rgb& b, const Matrix* m) {
  const auto x = seen(a, m), y = seen(b, m);
  return std::hypot(x[0] - y[0], x[1] - y[1], x[2] - y[2]);
}

// The smallest separation, over normal, deuteranope and protanope vision, of the colour
// pairs the HUD relies on: punch vs hit, and each highlight against the body it lights up.
double worstSeparation(const Palette& p) {
  double worst = 1e9;
  for (const Matrix* m : {static_cast<const Matrix*>(nullptr), &kDeuteranopia, &kProtanopia})
    for (const auto& [a, b] : {std::pair{p.punch, p.hit}, std::pair{p.punch, p.opponent}, std::pair{p.hit, p.opponent},
                               std::pair{p.punch, p.player}, std::pair{p.move, p.punch}})
      worst = std::min(worst, apart(a, b, m));
  return worst;
}

}  // namespace

TEST_CASE("the colour-blind palette separates the HUD's colours for colour-blind players", "[palette]") {
  const Palette cb = palette(PaletteKind::Colorblind), standard = palette(PaletteKind::Standard);
  CHECK(worstSeparation(cb) > 100);
  // The paper's green and red fall together for a deuteranope: the check above can fail.
  CHECK(apart(standard.punch, standard.hit, &kDeuteranopia) < 100);
  CHECK(apart(standard.punch, standard.hit, nullptr) > 200);
  // Okabe-Ito's blue, orange and yellow.
  CHECK(cb.punch == Rgb{0, 114, 178});
  CHECK(cb.hit == Rgb{230, 159, 0});
  CHECK(cb.move == Rgb{240, 228, 66});
}

TEST_CASE("the fighters differ from each other, the floor and every highlight", "[palette]") {
  for (PaletteKind k : {PaletteKind::Standard, PaletteKind::Colorblind}) {
    const Palette p = palette(k);
    CHECK(apart(p.player, p.opponent, nullptr) > 150);
    for (const Rgb& h : {p.punch, p.hit, p.move}) {
      CHECK(apart(p.player, h, nullptr) > 80);
      CHECK(apart(p.opponent, h, nullptr) > 80);
    }
    CHECK(p.text == Rgb{255, 255, 255});
  }
}

TEST_CASE("palette names", "[palette]") {
  CHECK(parsePaletteKind("standard") == PaletteKind::Standard);
  CHECK(parsePaletteKind("colorblind") == PaletteKind::Colorblind);
  CHECK_FALSE(parsePaletteKind("colourblind"));
  CHECK(paletteName(PaletteKind::Colorblind) == "colorblind");
}
