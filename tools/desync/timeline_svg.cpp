// The picture of a `kumite-desync match` run: one row per quantity over match time (round
// trip, input delay, stalls, desyncs found and corrected, faults active), host and joiner in
// two colours. Plain SVG, no dependencies: it opens in any browser.

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "match_run.h"

namespace kumite::desync {
namespace {

constexpr double kLeft = 130, kWidth = 900, kRowH = 70, kGap = 18, kTop = 40;
constexpr const char* kColour[2] = {"#1f77b4", "#d62728"};  // host, joiner

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

}  // namespace

std::string timelineSvg(const MatchRun& run) {
  double t_end = std::max(1.0, run.match_seconds);
  for (const auto& st : run.status)
    for (const StatusSample& s : st) t_end = std::max(t_end, s.t);
  auto x = [&](double t) { return kLeft + kWidth * std::clamp(t / t_end, 0.0, 1.0); };
  const char* rows[] = {"round trip (ms)", "input delay (frames)", "stalled", "desyncs", "faults"};
  const int n_rows = 5;
  const double height = kTop + n_rows * (kRowH + kGap) + 40;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kLeft + kWidth + 30 << "\" height=\"" << height
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << kLeft << "\" y=\"20\" font-size=\"14\">kumite-desync match: " << run.script.name << ", " << run.frames
    << " frames, seed " << run.seed << (run.no_snapshots ? ", snapshots off" : "") << "  (<tspan fill=\"" << kColour[0]
    << "\">host</tspan>, <tspan fill=\"" << kColour[1] << "\">joiner</tspan>)</text>\n";
  auto rowTop = [&](int r) { return kTop + r * (kRowH + kGap); };
  for (int r = 0; r < n_rows; ++r) {
    o << "<rect x=\"" << kLeft << "\" y=\"" << rowTop(r) << "\" width=\"" << kWidth << "\" height=\"" << kRowH
      << "\" fill=\"#f6f6f6\" stroke=\"#ccc\"/>\n<text x=\"8\" y=\"" << rowTop(r) + kRowH / 2 + 4 << "\">" << rows[r]
      << "</text>\n";
  }
  // Faults first, as bands behind every row.
  for (const FaultEvent& f : run.faults) {
    if (!f.done) continue;
    const double w = std::max(2.0, x(f.end_t) - x(f.start_t));
    o << "<rect x=\"" << num(x(f.start_t)) << "\" y=\"" << kTop << "\" width=\"" << num(w) << "\" height=\""
      << rowTop(n_rows - 1) + kRowH - kTop << "\" fill=\"#ffb000\" opacity=\"0.18\"/>\n";
    o << "<rect x=\"" << num(x(f.start_t)) << "\" y=\"" << rowTop(4) + 20 << "\" width=\"" << num(w)
      << "\" height=\"30\" fill=\"#ffb000\"/>\n"
      << "<text x=\"" << num(x(f.start_t) + 3) << "\" y=\"" << rowTop(4) + 15 << "\">" << f.what << "</text>\n";
  }
  // Line rows: round trip and input delay, scaled to their largest value.
  auto line = [&](int row, auto value) {
    double top = 1;
    for (const auto& st : run.status)
      for (const StatusSample& s : st) top = std::max(top, value(s));
    o << "<text x=\"" << kLeft - 4 << "\" y=\"" << rowTop(row) + 10 << "\" text-anchor=\"end\" font-size=\"10\">" << num(top)
      << "</text>\n";
    for (int p = 0; p < 2; ++p) {
      o << "<polyline fill=\"none\" stroke=\"" << kColour[p] << "\" stroke-width=\"1.5\" points=\"";
      for (const StatusSample& s : run.status[static_cast<std::size_t>(p)])
        o << num(x(s.t)) << "," << num(rowTop(row) + kRowH - 4 - (kRowH - 8) * value(s) / top) << " ";
      o << "\"/>\n";
    }
  };
  line(0, [](const StatusSample& s) { return s.rtt_ms; });
  line(1, [](const StatusSample& s) { return static_cast<double>(s.delay); });
  // Stalls: a bar wherever a peer waited.
  for (int p = 0; p < 2; ++p) {
    const auto& st = run.status[static_cast<std::size_t>(p)];
    for (std::size_t i = 0; i + 1 < st.size(); ++i)
      if (st[i].waiting)
        o << "<rect x=\"" << num(x(st[i].t)) << "\" y=\"" << rowTop(2) + 8 + p * 30 << "\" width=\""
          << num(std::max(1.0, x(st[i + 1].t) - x(st[i].t))) << "\" height=\"24\" fill=\"" << kColour[p] << "\"/>\n";
  }
  // Desyncs: a triangle when found, a circle when corrected, joined by a line.
  for (const DesyncEvent& d : run.desyncs) {
    const int p = static_cast<int>(d.peer);
    const double y = rowTop(3) + 20 + p * 30;
    o << "<path d=\"M" << num(x(d.t)) << "," << num(y - 7) << " l6,12 l-12,0 z\" fill=\"" << kColour[p] << "\"><title>" << d.text
      << "</title></path>\n";
    if (d.corrected_t)
      o << "<line x1=\"" << num(x(d.t)) << "\" y1=\"" << y << "\" x2=\"" << num(x(*d.corrected_t)) << "\" y2=\"" << y
        << "\" stroke=\"" << kColour[p] << "\"/>\n<circle cx=\"" << num(x(*d.corrected_t)) << "\" cy=\"" << y
        << "\" r=\"5\" fill=\"white\" stroke=\"" << kColour[p] << "\" stroke-width=\"2\"/>\n";
    else
      o << "<text x=\"" << num(x(d.t) + 8) << "\" y=\"" << y + 4 << "\" fill=\"" << kColour[p] << "\">uncorrected</text>\n";
  }
  // The time axis.
  const double axis_y = rowTop(n_rows - 1) + kRowH + 16;
  const double step = t_end > 120 ? 30 : t_end > 40 ? 10 : t_end > 10 ? 2 : 1;
  for (double t = 0; t <= t_end + 1e-9; t += step)
    o << "<text x=\"" << num(x(t)) << "\" y=\"" << axis_y << "\" text-anchor=\"middle\" font-size=\"10\">" << num(t)
      << " s</text>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace kumite::desync
