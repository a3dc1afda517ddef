#include "export/report_html.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "export/network_lines.hpp"
#include "export/text_output.hpp"

namespace trenchtrace::exporting {
namespace {

constexpr double kK2 = 2.4477;  // sqrt(chi2_2(0.95)): 95 % ellipse of a 2-D Gaussian
constexpr double kRadToDeg = 180.0 / M_PI;

// ---- text ------------------------------------------------------------------------------------

std::string esc(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

// A number for the page; "&#8211;" (a dash) when missing.
std::string num(double v, int decimals) {
  const std::string s = fixedDecimals(v, decimals);
  return s.empty() ? "&#8211;" : s;
}
// A number for an attribute or an SVG coordinate.
std::string att(double v, int decimals = 3) {
  const std::string s = fixedDecimals(v, decimals);
  return s.empty() ? "NaN" : s;
}

std::string letter(DtDictClass c) { return std::string(1, classLetter(c)); }
std::string classBadge(DtDictClass c) {
  return "<span class=\"cls cls-" + letter(c) + "\">" + letter(c) + "</span>";
}
std::string timeOfDay(UtcTime t) { return t.iso8601Millis().substr(11, 8); }
// Ids of HTML elements: letters, digits, '-', '_' only.
std::string idPart(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  return out;
}

double classABound_m(const ReportExtras& x) {
  return x.survey && x.survey->flexible_network ? kClassABoundFlexible_m : kClassABoundRigid_m;
}

// ---- plot helpers ----------------------------------------------------------------------------

double niceStep(double rough) {
  if (!(rough > 0)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(rough)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= rough) return m * p;
  return 10 * p;
}

struct Box {
  double x0, x1, y0, y1;
  void add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  bool empty() const { return !(x1 >= x0 && y1 >= y0); }
};
Box emptyBox() { return {INFINITY, -INFINITY, INFINITY, -INFINITY}; }

// E/N to SVG, one scale on both axes (a map), north up.
struct MapView {
  double E0, N1, scale;     // world origin (left, top) and px per metre
  double left, top, w, h;   // plot area (px)
  double x(double E) const { return left + (E - E0) * scale; }
  double y(double N) const { return top + (N1 - N) * scale; }
};

struct Ellipse {
  double a_m, b_m, angle_deg;  // semi-axes of the 95 % ellipse; major axis angle from E, anticlockwise
};
Ellipse ellipse95(const SurveyedPosition& p) {
  const double a = p.sigma_E_m * p.sigma_E_m, c = p.sigma_N_m * p.sigma_N_m, b = p.cov_EN_m2;
  const double mid = 0.5 * (a + c), r = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  return {kK2 * std::sqrt(std::max(mid + r, 0.0)), kK2 * std::sqrt(std::max(mid - r, 0.0)),
          0.5 * std::atan2(2 * b, a - c) * kRadToDeg};
}

std::string polyline(const std::vector<std::pair<double, double>>& pts, const std::string& cls) {
  if (pts.size() < 2) return {};
  std::string s = "<polyline class=\"" + cls + "\" points=\"";
  for (const auto& [x, y] : pts) s += att(x, 1) + "," + att(y, 1) + " ";
  s.back() = '"';
  return s + "/>\n";
}

// ---- the trace plot --------------------------------------------------------------------------

std::string tracePlot(const SurveyResult& r, const ReportExtras& x) {
  // Extent: the fused trace, the stations and the dead reckoning; the GNSS fixes only when they
  // are near it (a fix 200 m off would shrink the network to a dot), the others are counted.
  Box box = emptyBox();
  for (const auto& e : r.epochs) box.add(e.position.E_m, e.position.N_m);
  for (const auto& s : r.stations) box.add(s.position.E_m, s.position.N_m);
  for (const auto& p : x.dead_reckoned) box.add(p.E_m, p.N_m);
  if (box.empty()) return "<p>No position to plot.</p>\n";
  const double span0 = std::max({box.x1 - box.x0, box.y1 - box.y0, 10.0});
  std::size_t outside = 0;
  for (const auto& f : x.gnss_fixes) {
    const bool near = f.E_m > box.x0 - span0 && f.E_m < box.x1 + span0 && f.N_m > box.y0 - span0 && f.N_m < box.y1 + span0;
    if (near) box.add(f.E_m, f.N_m);
    else ++outside;
  }
  const double pad = 0.06 * std::max(box.x1 - box.x0, box.y1 - box.y0) + 1.0;
  box.x0 -= pad, box.x1 += pad, box.y0 -= pad, box.y1 += pad;

  const double W = 760, left = 78, right = 16, top = 14, bottom = 40;
  const double pw = W - left - right;
  const double scale = std::min(pw / (box.x1 - box.x0), 620.0 / (box.y1 - box.y0));
  const double ph = (box.y1 - box.y0) * scale;
  const MapView v{box.x0, box.y1, scale, left, top, (box.x1 - box.x0) * scale, ph};
  const double H = top + ph + bottom;

  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" id=\"trace-plot\" viewBox=\"0 0 " << att(W, 0) << " "
    << att(H, 0) << "\" role=\"img\" aria-label=\"Trace plot, E/N metres\">\n";
  s << "<rect class=\"frame\" x=\"" << att(left, 1) << "\" y=\"" << att(top, 1) << "\" width=\"" << att(v.w, 1)
    << "\" height=\"" << att(ph, 1) << "\"/>\n";
  // Grid and axes, in E/N metres.
  const double step = niceStep(std::max(box.x1 - box.x0, box.y1 - box.y0) / 6);
  for (double E = std::ceil(box.x0 / step) * step; E <= box.x1; E += step)
    s << "<line class=\"grid\" x1=\"" << att(v.x(E), 1) << "\" y1=\"" << att(top, 1) << "\" x2=\"" << att(v.x(E), 1)
      << "\" y2=\"" << att(top + ph, 1) << "\"/><text class=\"tick\" x=\"" << att(v.x(E), 1) << "\" y=\""
      << att(top + ph + 14, 1) << "\" text-anchor=\"middle\">" << num(E, step < 1 ? 1 : 0) << "</text>\n";
  for (double N = std::ceil(box.y0 / step) * step; N <= box.y1; N += step)
    s << "<line class=\"grid\" x1=\"" << att(left, 1) << "\" y1=\"" << att(v.y(N), 1) << "\" x2=\"" << att(left + v.w, 1)
      << "\" y2=\"" << att(v.y(N), 1) << "\"/><text class=\"tick\" x=\"" << att(left - 4, 1) << "\" y=\""
      << att(v.y(N) + 4, 1) << "\" text-anchor=\"end\">" << num(N, step < 1 ? 1 : 0) << "</text>\n";
  s << "<text class=\"axis\" x=\"" << att(left + v.w / 2, 1) << "\" y=\"" << att(H - 6, 1)
    << "\" text-anchor=\"middle\">E (m, " << esc(r.crs) << ")</text>\n";
  s << "<text class=\"axis\" transform=\"translate(12 " << att(top + ph / 2, 1)
    << ") rotate(-90)\" text-anchor=\"middle\">N (m)</text>\n";

  // GNSS fixes, dead reckoning, fused trace.
  for (const auto& f : x.gnss_fixes)
    if (f.E_m > box.x0 && f.E_m < box.x1 && f.N_m > box.y0 && f.N_m < box.y1)
      s << "<circle class=\"gnss\" cx=\"" << att(v.x(f.E_m), 1) << "\" cy=\"" << att(v.y(f.N_m), 1) << "\" r=\"2\"/>\n";
  std::vector<std::pair<double, double>> pts;
  const std::size_t every = std::max<std::size_t>(1, x.dead_reckoned.size() / 1500);
  for (std::size_t i = 0; i < x.dead_reckoned.size(); i += every)
    pts.emplace_back(v.x(x.dead_reckoned[i].E_m), v.y(x.dead_reckoned[i].N_m));
  s << polyline(pts, "pdr");
  pts.clear();
  for (const auto& e : r.epochs) pts.emplace_back(v.x(e.position.E_m), v.y(e.position.N_m));
  s << polyline(pts, "fused");

  // Stations with their 95 % ellipses, drawn larger when they would be too small to see.
  double largest = 0;
  for (const auto& st : r.stations)
    if (!st.known) largest = std::max(largest, ellipse95(st.position).a_m);
  double exaggeration = 1;
  for (double f : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) {
    exaggeration = f;
    if (largest * f * scale >= 8.0) break;
  }
  for (const auto& st : r.stations) {
    const double cx = v.x(st.position.E_m), cy = v.y(st.position.N_m);
    if (!st.known) {
      const Ellipse el = ellipse95(st.position);
      s << "<ellipse class=\"ell\" cx=\"" << att(cx, 1) << "\" cy=\"" << att(cy, 1) << "\" rx=\""
        << att(el.a_m * exaggeration * scale, 2) << "\" ry=\"" << att(el.b_m * exaggeration * scale, 2)
        << "\" transform=\"rotate(" << att(-el.angle_deg, 1) << " " << att(cx, 1) << " " << att(cy, 1) << ")\"/>\n";
      s << "<circle class=\"station\" cx=\"" << att(cx, 1) << "\" cy=\"" << att(cy, 1) << "\" r=\"3.5\"/>\n";
    } else {
      s << "<polygon class=\"known\" points=\"" << att(cx, 1) << "," << att(cy - 7, 1) << " " << att(cx - 6, 1) << ","
        << att(cy + 4.5, 1) << " " << att(cx + 6, 1) << "," << att(cy + 4.5, 1) << "\"/>\n";
    }
    s << "<text class=\"label\" x=\"" << att(cx + 8, 1) << "\" y=\"" << att(cy - 6, 1) << "\">" << esc(st.id) << "</text>\n";
  }

  // Scale bar (bottom left) and grid north arrow (top right).
  const double bar_m = niceStep(0.2 * (box.x1 - box.x0));
  const double bx = left + 12, by = top + ph - 14;
  s << "<rect class=\"bar\" x=\"" << att(bx, 1) << "\" y=\"" << att(by - 4, 1) << "\" width=\"" << att(bar_m * scale, 1)
    << "\" height=\"4\"/><text class=\"tick\" x=\"" << att(bx + bar_m * scale / 2, 1) << "\" y=\"" << att(by - 8, 1)
    << "\" text-anchor=\"middle\">" << num(bar_m, bar_m < 1 ? 1 : 0) << " m</text>\n";
  const double nx = left + v.w - 26, ny = top + 12;
  s << "<polygon class=\"north\" points=\"" << att(nx, 1) << "," << att(ny, 1) << " " << att(nx - 7, 1) << ","
    << att(ny + 26, 1) << " " << att(nx, 1) << "," << att(ny + 20, 1) << " " << att(nx + 7, 1) << "," << att(ny + 26, 1)
    << "\"/><text class=\"label\" x=\"" << att(nx, 1) << "\" y=\"" << att(ny + 40, 1)
    << "\" text-anchor=\"middle\">N</text>\n";
  s << "</svg>\n";

  s << "<p class=\"legend\"><span class=\"key k-gnss\"></span>GNSS fixes (" << x.gnss_fixes.size() << ")"
    << "<span class=\"key k-pdr\"></span>steps and heading (dead reckoning)"
    << "<span class=\"key k-fused\"></span>fused trace (" << r.epochs.size() << " epochs)"
    << "<span class=\"key k-station\"></span>station, 95 % error ellipse"
    << (exaggeration > 1 ? " &#215;" + att(exaggeration, 0) : std::string()) << "<span class=\"key k-known\"></span>known point"
    << ". Grid north up; axes in metres of " << esc(r.crs) << ".";
  if (outside > 0) s << " " << outside << " GNSS fixes lie outside the plot.";
  s << "</p>\n";
  return s.str();
}

// ---- accuracy along the trace ----------------------------------------------------------------

std::string accuracyPlot(const SurveyResult& r, const ReportExtras& x) {
  if (r.epochs.size() < 2) return "<p>Too few epochs to plot.</p>\n";
  const UtcTime t0 = r.epochs.front().time;
  const double span_s = std::max(1.0, r.epochs.back().time.secondsSince(t0));
  double vmax = 0;
  for (const auto& e : r.epochs) vmax = std::max({vmax, e.position.bound95_xy_m, e.position.bound95_z_m});
  const double a_bound = classABound_m(x);
  const double ymax = std::max(1.8, std::min(std::isfinite(vmax) ? vmax * 1.1 : 1.8, 6.0));

  const double W = 760, H = 300, left = 52, right = 16, top = 12, bottom = 40;
  const double pw = W - left - right, ph = H - top - bottom;
  const auto X = [&](UtcTime t) { return left + t.secondsSince(t0) / span_s * pw; };
  const auto Y = [&](double v) { return top + ph - std::clamp(v, 0.0, ymax) / ymax * ph; };

  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" id=\"accuracy-plot\" viewBox=\"0 0 " << att(W, 0) << " "
    << att(H, 0) << "\" role=\"img\" aria-label=\"95 % bounds along the trace\">\n";
  // Stops shaded.
  for (std::size_t i = 0; i < r.epochs.size();) {
    if (r.epochs[i].station.empty()) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < r.epochs.size() && r.epochs[j + 1].station == r.epochs[i].station) ++j;
    s << "<rect class=\"stop\" x=\"" << att(X(r.epochs[i].time), 1) << "\" y=\"" << att(top, 1) << "\" width=\""
      << att(std::max(1.0, X(r.epochs[j].time) - X(r.epochs[i].time)), 1) << "\" height=\"" << att(ph, 1)
      << "\"/><text class=\"tick\" x=\"" << att(0.5 * (X(r.epochs[i].time) + X(r.epochs[j].time)), 1) << "\" y=\""
      << att(top + 11, 1) << "\" text-anchor=\"middle\">" << esc(r.epochs[i].station) << "</text>\n";
    i = j + 1;
  }
  s << "<rect class=\"frame\" x=\"" << att(left, 1) << "\" y=\"" << att(top, 1) << "\" width=\"" << att(pw, 1)
    << "\" height=\"" << att(ph, 1) << "\"/>\n";
  const double ystep = niceStep(ymax / 6);
  for (double v = 0; v <= ymax + 1e-9; v += ystep)
    s << "<line class=\"grid\" x1=\"" << att(left, 1) << "\" y1=\"" << att(Y(v), 1) << "\" x2=\"" << att(left + pw, 1)
      << "\" y2=\"" << att(Y(v), 1) << "\"/><text class=\"tick\" x=\"" << att(left - 4, 1) << "\" y=\""
      << att(Y(v) + 4, 1) << "\" text-anchor=\"end\">" << num(v, ystep < 1 ? 1 : 0) << "</text>\n";
  const double xstep = niceStep(span_s / 8);
  for (double t = 0; t <= span_s + 1e-9; t += xstep)
    s << "<text class=\"tick\" x=\"" << att(left + t / span_s * pw, 1) << "\" y=\"" << att(top + ph + 14, 1)
      << "\" text-anchor=\"middle\">" << num(t, 0) << "</text>\n";
  s << "<text class=\"axis\" x=\"" << att(left + pw / 2, 1) << "\" y=\"" << att(H - 6, 1)
    << "\" text-anchor=\"middle\">time since " << timeOfDay(t0) << " UTC (s)</text>\n";
  s << "<text class=\"axis\" transform=\"translate(12 " << att(top + ph / 2, 1)
    << ") rotate(-90)\" text-anchor=\"middle\">95 % bound (m)</text>\n";
  // Class thresholds.
  for (const auto& [bound, label] : {std::pair{a_bound, std::string("A")}, std::pair{kClassBBound_m, std::string("B")}})
    s << "<line class=\"threshold th-" << label << "\" x1=\"" << att(left, 1) << "\" y1=\"" << att(Y(bound), 1)
      << "\" x2=\"" << att(left + pw, 1) << "\" y2=\"" << att(Y(bound), 1) << "\"/><text class=\"thl\" x=\""
      << att(left + pw - 4, 1) << "\" y=\"" << att(Y(bound) - 3, 1) << "\" text-anchor=\"end\">class " << label
      << " &#8804; " << num(bound, 2) << " m</text>\n";
  // Series; a gap of more than 5 s breaks the line.
  const auto series = [&](auto value, const std::string& cls) {
    std::vector<std::pair<double, double>> pts;
    std::string out;
    for (std::size_t i = 0; i < r.epochs.size(); ++i) {
      if (i > 0 && r.epochs[i].time.secondsSince(r.epochs[i - 1].time) > 5.0) out += polyline(pts, cls), pts.clear();
      const double v = value(r.epochs[i].position);
      if (std::isfinite(v)) pts.emplace_back(X(r.epochs[i].time), Y(v));
    }
    return out + polyline(pts, cls);
  };
  s << series([](const SurveyedPosition& p) { return 1.96 * p.sigma_E_m; }, "s-e");
  s << series([](const SurveyedPosition& p) { return 1.96 * p.sigma_N_m; }, "s-n");
  s << series([](const SurveyedPosition& p) { return p.bound95_z_m; }, "s-h");
  s << series([](const SurveyedPosition& p) { return p.bound95_xy_m; }, "s-xy");
  s << "</svg>\n";
  s << "<p class=\"legend\"><span class=\"key k-xy\"></span>horizontal 95 % bound (classed XY)"
    << "<span class=\"key k-e\"></span>E: 1.96 &#963;<sub>E</sub><span class=\"key k-n\"></span>N: 1.96 &#963;<sub>N</sub>"
    << "<span class=\"key k-h\"></span>H: 1.96 &#963;<sub>H</sub> (classed Z). Shaded: stops. Values above "
    << num(ymax, 1) << " m are drawn at the top.</p>\n";
  return s.str();
}

// ---- tables ----------------------------------------------------------------------------------

std::string classSummary(const NetworkClassLengths& L) {
  std::ostringstream s;
  s << "<table class=\"classes\"><thead><tr><th>Class</th><th>Horizontal (XY)</th><th>%</th><th>Vertical (Z)</th>"
       "<th>%</th></tr></thead><tbody>\n";
  for (DtDictClass c : {DtDictClass::A, DtDictClass::B, DtDictClass::C}) {
    const std::string l = letter(c);
    const auto pct = [&](const ClassLengths& x) {
      return x.total_m() > 0 ? num(100 * x.of(c) / x.total_m(), 0) + " %" : std::string("&#8211;");
    };
    s << "<tr><td>" << classBadge(c) << "</td><td class=\"n\" id=\"class-xy-" << l << "\" data-length-m=\""
      << att(L.xy.of(c), 3) << "\">" << num(L.xy.of(c), 1) << " m</td><td class=\"n\">" << pct(L.xy)
      << "</td><td class=\"n\" id=\"class-z-" << l << "\" data-length-m=\"" << att(L.z.of(c), 3) << "\">"
      << num(L.z.of(c), 1) << " m</td><td class=\"n\">" << pct(L.z) << "</td></tr>\n";
  }
  s << "<tr class=\"total\"><td>Total</td><td class=\"n\" id=\"network-length\" data-length-m=\"" << att(L.xy.total_m(), 3)
    << "\">" << num(L.xy.total_m(), 1) << " m</td><td></td><td class=\"n\">" << num(L.z.total_m(), 1)
    << " m</td><td></td></tr>\n</tbody></table>\n";
  // One bar per axis, A / B / C in proportion.
  for (const auto& [name, x] : {std::pair{std::string("XY"), L.xy}, std::pair{std::string("Z"), L.z}}) {
    if (!(x.total_m() > 0)) continue;
    s << "<div class=\"bar-row\"><span class=\"bar-label\">" << name << "</span><div class=\"classbar\">";
    for (DtDictClass c : {DtDictClass::A, DtDictClass::B, DtDictClass::C})
      if (x.of(c) > 0)
        s << "<div class=\"seg cls-" << letter(c) << "\" style=\"width:" << att(100 * x.of(c) / x.total_m(), 2)
          << "%\">" << letter(c) << "</div>";
    s << "</div></div>\n";
  }
  return s.str();
}

std::string segmentsTable(const SurveyResult& r) {
  std::ostringstream s;
  s << "<table><thead><tr><th>Segment</th><th>Length (m)</th><th>Class XY</th><th>Class Z</th></tr></thead><tbody>\n";
  for (const auto& line : resolveNetworkLines(r))
    for (std::size_t i = 1; i < line.stations.size(); ++i) {
      const StationResult& a = *line.stations[i - 1];
      const StationResult& b = *line.stations[i];
      s << "<tr><td>" << esc(a.id) << " &#8211; " << esc(b.id) << "</td><td class=\"n\">"
        << num(std::hypot(b.position.E_m - a.position.E_m, b.position.N_m - a.position.N_m), 2) << "</td><td>"
        << classBadge(worseClass(a.position.class_xy, b.position.class_xy)) << "</td><td>"
        << classBadge(worseClass(a.position.class_z, b.position.class_z)) << "</td></tr>\n";
    }
  s << "</tbody></table>\n";
  return s.str();
}

std::string stationsTable(const SurveyResult& r) {
  std::ostringstream s;
  s << "<table><thead><tr><th>Station</th><th>E (m)</th><th>N (m)</th><th>H (m)</th><th>&#963;E</th><th>&#963;N</th>"
       "<th>&#963;H</th><th>95 % XY</th><th>95 % Z</th><th>XY</th><th>Z</th><th>Visits</th></tr></thead><tbody>\n";
  for (const auto& st : r.stations) {
    const SurveyedPosition& p = st.position;
    s << "<tr id=\"station-" << idPart(st.id) << "\" data-e-m=\"" << att(p.E_m) << "\" data-n-m=\"" << att(p.N_m)
      << "\" data-h-m=\"" << att(p.H_m) << "\"><td>" << esc(st.id) << (st.known ? " <em>(known)</em>" : "")
      << "</td><td class=\"n\">" << num(p.E_m, 3) << "</td><td class=\"n\">" << num(p.N_m, 3) << "</td><td class=\"n\">"
      << num(p.H_m, 3) << "</td><td class=\"n\">" << num(p.sigma_E_m, 3) << "</td><td class=\"n\">"
      << num(p.sigma_N_m, 3) << "</td><td class=\"n\">" << num(p.sigma_H_m, 3) << "</td><td class=\"n\">"
      << num(p.bound95_xy_m, 3) << "</td><td class=\"n\">" << num(p.bound95_z_m, 3) << "</td><td>"
      << classBadge(p.class_xy) << "</td><td>" << classBadge(p.class_z) << "</td><td class=\"n\">" << st.visits
      << "</td></tr>\n";
  }
  s << "</tbody></table>\n<p class=\"note\">&#963;: 1-sigma per axis (m). 95 % XY: radius of the circle holding the 95 % "
       "error ellipse (2.4477 &#8730;&#955;<sub>max</sub>); 95 % Z: 1.96 &#963;H. Known points are given, not measured.</p>\n";
  return s.str();
}

std::string misclosureTable(const ReportExtras& x) {
  if (x.misclosures.empty()) return "<p>No stop on a known point after walking: no misclosure.</p>\n";
  std::ostringstream s;
  s << "<table><thead><tr><th>Known point</th><th>Walked (m)</th><th>dE (m)</th><th>dN (m)</th><th>dH (m)</th>"
       "<th>Horizontal (m)</th><th>per 100 m walked</th></tr></thead><tbody>\n";
  for (std::size_t i = 0; i < x.misclosures.size(); ++i) {
    const auto& m = x.misclosures[i];
    const double h = std::hypot(m.dE_m, m.dN_m);
    s << "<tr id=\"misclosure-" << i << "\" data-station=\"" << esc(m.station) << "\" data-horizontal-m=\"" << att(h, 4)
      << "\" data-dh-m=\"" << att(m.dH_m, 4) << "\"><td>" << esc(m.station) << "</td><td class=\"n\">" << num(m.walked_m, 1)
      << "</td><td class=\"n\">" << num(m.dE_m, 3) << "</td><td class=\"n\">" << num(m.dN_m, 3) << "</td><td class=\"n\">"
      << num(m.dH_m, 3) << "</td><td class=\"n\"><strong>" << num(h, 3) << "</strong></td><td class=\"n\">"
      << (m.walked_m > 0 ? num(100 * h / m.walked_m, 2) + " m" : std::string("&#8211;")) << "</td></tr>\n";
  }
  s << "</tbody></table>\n<p class=\"note\">Known coordinates minus the estimate before it was closed on them.</p>\n";
  return s.str();
}

std::string protocolTable(const ReportExtras& x) {
  if (x.protocol.empty()) return "<p>The protocol was not checked.</p>\n";
  std::ostringstream s;
  s << "<table class=\"protocol\"><thead><tr><th>Step</th><th>Result</th><th>Time (UTC)</th><th>What was measured</th>"
       "</tr></thead><tbody>\n";
  for (const auto& c : x.protocol)
    s << "<tr id=\"protocol-" << idPart(c.id) << "\" data-passed=\"" << (c.passed ? "true" : "false") << "\" class=\""
      << (c.passed ? "ok" : "bad") << "\"><td>" << esc(c.name) << "</td><td><span class=\"mark "
      << (c.passed ? "mark-ok\">&#10003; detected" : "mark-bad\">&#10007; missing") << "</span></td><td>"
      << (c.time ? timeOfDay(*c.time) : std::string("&#8211;")) << "</td><td>" << esc(c.detail) << "</td></tr>\n";
  s << "</tbody></table>\n";
  return s.str();
}

// ---- certification ---------------------------------------------------------------------------

std::string kindName(const std::string& kind) {
  std::string s = kind;
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

// The line under the verdict: certified, or not and why (the required calibrations that fail).
std::string certificationLine(const ReportExtras& x) {
  std::ostringstream s;
  if (!x.certification) {
    s << "<p class=\"cert cert-no\" id=\"certification\" data-certified=\"unknown\"><strong>Certification not "
         "checked</strong></p>\n";
    return s.str();
  }
  const CertificationStatus& c = *x.certification;
  s << "<p class=\"cert " << (c.certified ? "cert-yes" : "cert-no") << "\" id=\"certification\" data-certified=\""
    << (c.certified ? "true" : "false") << "\">";
  if (c.certified) {
    s << "<strong>Certified survey</strong>: every required calibration (";
    std::string kinds;
    for (const CalibrationCheck& k : c.checks)
      if (k.required) kinds += (kinds.empty() ? "" : ", ") + kindName(k.kind);
    s << esc(kinds) << ") made, passed, before the survey and valid on its date.";
  } else {
    s << "<strong>Not certified</strong>: ";
    std::string why;
    for (const CalibrationCheck& k : c.checks)
      if (k.required && k.state != CalibrationState::Valid) why += (why.empty() ? "" : "; ") + k.message;
    s << esc(why.empty() ? std::string("no required calibration checked") : why) << ".";
  }
  s << "</p>\n";
  return s.str();
}

std::string certificationTable(const ReportExtras& x) {
  if (!x.certification) return "<p class=\"warn\">Calibrations not checked.</p>\n";
  std::ostringstream s;
  s << "<table class=\"calibrations\"><thead><tr><th>Calibration</th><th>Required</th><th>State</th><th>Profile</th>"
       "<th>Made</th><th>Valid until</th><th>Detail</th></tr></thead><tbody>\n";
  for (const CalibrationCheck& k : x.certification->checks) {
    const bool ok = k.state == CalibrationState::Valid;
    s << "<tr id=\"calibration-" << idPart(k.kind) << "\" data-state=\"" << esc(stateName(k.state))
      << "\" data-required=\"" << (k.required ? "true" : "false") << "\"" << (ok || !k.required ? "" : " class=\"bad\"")
      << "><td>" << esc(kindName(k.kind)) << "</td><td>" << (k.required ? "yes" : "no (informative)")
      << "</td><td class=\"mark " << (ok ? "mark-ok" : "mark-bad") << "\">" << esc(stateName(k.state)) << "</td><td>"
      << esc(k.profile.empty() ? std::string("survey file") : k.profile) << "</td><td>"
      << (k.date ? esc(k.date->iso8601Millis().substr(0, 10)) : "-") << "</td><td>"
      << (k.valid_until ? esc(k.valid_until->iso8601Millis().substr(0, 10)) : "-") << "</td><td>" << esc(k.message)
      << "</td></tr>\n";
  }
  s << "</tbody></table>\n";
  return s.str();
}

std::string row(const std::string& k, const std::string& v) { return "<tr><th>" + k + "</th><td>" + v + "</td></tr>\n"; }

std::string metadataTables(const SurveyResult& r, const ReportExtras& x) {
  std::ostringstream s;
  const Survey* sv = x.survey;
  s << "<div class=\"cols\"><div><h3>Operator and calibrations</h3><table class=\"kv\">\n";
  if (sv) {
    s << row("Operator height", num(sv->operator_height_m, 2) + " m");
    s << row("Step model", "D = h&#183;a&#183;f + d, a = " + num(sv->step_model.a, 4) + ", d = " + num(sv->step_model.d_m, 4) +
                               " m (&#963; scale " + num(100 * sv->sigma_step_scale, 1) + " %)");
    s << row("Heading calibration", "scale " + num(sv->heading_scale, 4) + " (&#963; " + num(sv->sigma_heading_scale, 4) +
                                        "), offset " + num(sv->heading_offset_deg, 2) + "&#176; (&#963; " +
                                        num(sv->sigma_heading_offset_deg, 2) + "&#176;)");
    s << row("Phone above the points", num(sv->phone_above_point_m, 2) + " m");
  }
  s << "</table></div><div><h3>Frame and software</h3><table class=\"kv\">\n";
  s << row("CRS", esc(r.crs) + (sv ? " + " + esc(sv->vertical_crs) : " + " + esc(r.vertical_crs)));
  if (sv) s << row("Geoid grid", esc(sv->geoid_grid));
  if (!x.magnetic_model.empty())
    s << row("Magnetic model", esc(x.magnetic_model) + ", declination " + num(x.declination_deg, 2) + "&#176;");
  if (std::isfinite(x.convergence_deg)) s << row("Meridian convergence", num(x.convergence_deg, 3) + "&#176;");
  s << row("Class bounds", "A &#8804; " + num(classABound_m(x), 2) + " m" +
                               (sv && sv->flexible_network ? " (flexible network)" : "") + ", B &#8804; " +
                               num(kClassBBound_m, 2) + " m, C beyond (95 % bounds)");
  s << row("Method", esc(x.method));
  s << row("Software", "<span id=\"software-version\">" + esc(x.software_version) + "</span>");
  s << "</table></div></div>\n";
  s << "<h3>Calibrations and certification</h3>\n" << certificationTable(x);
  if (!x.frame_description.empty())
    s << "<p class=\"note small\"><strong>Coordinate operations:</strong> " << esc(x.frame_description) << "</p>\n";

  s << "<h3>Control points</h3>\n";
  bool any = false;
  std::ostringstream cp;
  if (sv) {
    std::vector<std::string> seen;
    for (const Station& st : sv->stations) {
      if (!st.known || std::find(seen.begin(), seen.end(), st.id) != seen.end()) continue;
      seen.push_back(st.id);
      any = true;
      cp << "<tr><td>" << esc(st.id) << "</td><td class=\"n\">" << num(st.known->E_m, 3) << "</td><td class=\"n\">"
         << num(st.known->N_m, 3) << "</td><td class=\"n\">" << num(st.known->H_m, 3) << "</td></tr>\n";
    }
  }
  if (any)
    s << "<table><thead><tr><th>Point</th><th>E (m)</th><th>N (m)</th><th>H (m)</th></tr></thead><tbody>\n"
      << cp.str() << "</tbody></table>\n";
  else
    s << "<p class=\"warn\">No control point: the survey is not tied to the legal frame.</p>\n";

  if (!x.parameters.empty()) {
    s << "<h3>Estimated parameters (" << esc(x.method) << ")</h3><table class=\"kv params\">\n";
    for (const auto& [k, v] : x.parameters) s << row(esc(k), num(v, std::abs(v) >= 100 ? 1 : 4));
    s << "</table>\n";
  }
  return s.str();
}

std::string joinCounts(const std::map<std::string, std::size_t>& m) {
  std::string s;
  for (const auto& [k, v] : m) s += (s.empty() ? "" : ", ") + esc(k) + " " + std::to_string(v);
  return s.empty() ? "&#8211;" : s;
}

std::string rejectedTables(const ReportExtras& x) {
  std::ostringstream s;
  std::size_t total = 0;
  s << "<table><thead><tr><th>File</th><th>Format</th><th>Lines</th><th>Records</th><th>Skipped</th>"
       "<th>Skipped, by reason</th><th>Not used, by kind</th></tr></thead><tbody>\n";
  for (std::size_t i = 0; i < x.tallies.size(); ++i) {
    const ReadTally& t = x.tallies[i];
    const std::string file = std::filesystem::path(t.file).filename().string();
    total += t.skippedTotal();
    s << "<tr id=\"tally-" << i << "\" data-skipped=\"" << t.skippedTotal() << "\"><td>" << esc(file) << "</td><td>"
      << esc(t.format) << "</td><td class=\"n\">" << t.lines << "</td><td class=\"n\">" << t.records
      << "</td><td class=\"n\">" << t.skippedTotal() << "</td><td>" << joinCounts(t.skipped) << "</td><td>"
      << joinCounts(t.ignored) << "</td></tr>\n";
  }
  s << "</tbody></table>\n";
  if (!x.rejected.empty()) {
    s << "<table class=\"kv\">\n";
    for (std::size_t i = 0; i < x.rejected.size(); ++i)
      s << "<tr id=\"rejected-" << i << "\" data-count=\"" << x.rejected[i].second << "\"><th>" << esc(x.rejected[i].first)
        << "</th><td class=\"n\">" << x.rejected[i].second << "</td></tr>\n";
    s << "</table>\n";
  }
  s << "<p class=\"note\">" << total << " input lines skipped in all.</p>\n";
  for (const ReadTally& t : x.tallies)
    for (const auto& n : t.notes) s << "<p class=\"note small\">" << esc(n) << "</p>\n";
  return s.str();
}

const char* kCss = R"CSS(
:root { --a:#1a7f37; --b:#b7791f; --c:#c62828; --ink:#1f2328; --mute:#57606a; --line:#d0d7de; }
* { box-sizing: border-box; }
body { font: 14px/1.4 "DejaVu Sans", "Liberation Sans", Arial, sans-serif; color: var(--ink); margin: 0 auto;
       max-width: 1000px; padding: 16px 24px; }
h1 { font-size: 22px; margin: 0 0 4px; }
h2 { font-size: 17px; border-bottom: 2px solid var(--line); padding-bottom: 3px; margin: 22px 0 8px; }
h3 { font-size: 14px; margin: 12px 0 6px; }
.sub { color: var(--mute); margin: 0 0 12px; }
.verdict { display: flex; align-items: center; gap: 14px; border: 3px solid var(--ink); border-radius: 10px;
           padding: 12px 16px; margin: 10px 0 6px; }
.verdict.v-A { border-color: var(--a); background: #e8f5ec; }
.verdict.v-B { border-color: var(--b); background: #fdf5e6; }
.verdict.v-C { border-color: var(--c); background: #fdeaea; }
.big { display: inline-flex; flex-direction: column; align-items: center; justify-content: center; min-width: 84px;
       height: 84px; border-radius: 10px; color: #fff; font-weight: bold; font-size: 44px; line-height: 1; }
.big small { font-size: 12px; font-weight: normal; margin-top: 4px; }
.big.proto { font-size: 30px; min-width: 110px; }
.headline { font-size: 21px; font-weight: bold; }
.cls-A { background: var(--a); } .cls-B { background: var(--b); } .cls-C { background: var(--c); }
.p-ok { background: var(--a); } .p-bad { background: #d9480f; }
.cls { display: inline-block; min-width: 22px; text-align: center; color: #fff; border-radius: 4px; font-weight: bold;
       padding: 0 4px; }
.facts { color: var(--mute); margin: 4px 0 0; }
table { border-collapse: collapse; margin: 4px 0 8px; width: 100%; }
th, td { border-bottom: 1px solid var(--line); padding: 3px 6px; text-align: left; vertical-align: top; }
thead th { background: #f6f8fa; font-size: 12px; }
td.n { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.kv th { width: 38%; font-weight: normal; color: var(--mute); }
table.classes { width: auto; min-width: 55%; }
table.params { width: auto; min-width: 50%; }
tr.total td { font-weight: bold; }
.bar-row { display: flex; align-items: center; gap: 8px; margin: 3px 0; max-width: 640px; }
.bar-label { width: 24px; font-weight: bold; }
.classbar { display: flex; flex: 1; height: 20px; border-radius: 4px; overflow: hidden; }
.classbar .seg { color: #fff; font-weight: bold; font-size: 12px; text-align: center; line-height: 20px; }
.protocol tr.bad td { background: #fff1e6; }
.mark { font-weight: bold; white-space: nowrap; } .mark-ok { color: var(--a); } .mark-bad { color: #d9480f; }
.warn { color: #d9480f; font-weight: bold; }
.cert { font-size: 16px; margin: 6px 0 0; padding: 4px 8px; border-radius: 6px; }
.cert-yes { background: #d6efdd; color: var(--a); } .cert-no { background: #fde2d2; color: #a33a0a; }
.calibrations tr.bad td { background: #fff1e6; }
.note, .legend { color: var(--mute); font-size: 12px; margin: 2px 0 8px; }
.small { font-size: 11px; }
.cols { display: flex; gap: 24px; } .cols > div { flex: 1; }
svg.plot { width: 100%; height: auto; display: block; border: 1px solid var(--line); background: #fff; }
svg .frame { fill: none; stroke: #8c959f; stroke-width: 1; }
svg .grid { stroke: #eaeef2; stroke-width: 1; }
svg .tick { font-size: 10px; fill: var(--mute); }
svg .axis { font-size: 11px; fill: var(--ink); }
svg .label { font-size: 12px; font-weight: bold; fill: var(--ink); }
svg .gnss { fill: #8c959f; fill-opacity: 0.55; }
svg .pdr { fill: none; stroke: #0969da; stroke-width: 1.5; stroke-dasharray: 5 3; }
svg .fused { fill: none; stroke: #1f2328; stroke-width: 2; }
svg .ell { fill: #d9480f; fill-opacity: 0.15; stroke: #d9480f; stroke-width: 1.2; }
svg .station { fill: #d9480f; stroke: #fff; stroke-width: 1; }
svg .known { fill: #8250df; stroke: #fff; stroke-width: 1; }
svg .bar { fill: var(--ink); } svg .north { fill: var(--ink); }
svg .stop { fill: #f6f8fa; }
svg .threshold { stroke-width: 1.5; stroke-dasharray: 6 4; } svg .th-A { stroke: var(--a); } svg .th-B { stroke: var(--b); }
svg .thl { font-size: 11px; fill: var(--mute); }
svg .s-xy { fill: none; stroke: #1f2328; stroke-width: 2.2; }
svg .s-e { fill: none; stroke: #0969da; stroke-width: 1.2; }
svg .s-n { fill: none; stroke: #1a7f37; stroke-width: 1.2; }
svg .s-h { fill: none; stroke: #d9480f; stroke-width: 1.5; }
.key { display: inline-block; width: 18px; height: 0; margin: 0 5px 3px 12px; vertical-align: middle;
       border-top: 3px solid #000; }
.key.k-gnss { width: 8px; height: 8px; border: 0; border-radius: 50%; background: #8c959f; }
.key.k-pdr { border-top: 2px dashed #0969da; } .key.k-fused { border-top-color: #1f2328; }
.key.k-station { width: 12px; height: 8px; border: 1.5px solid #d9480f; border-radius: 50%; background: #fbe3d6; }
.key.k-known { width: 0; height: 0; border-top: 0; border-left: 6px solid transparent; border-right: 6px solid transparent;
               border-bottom: 10px solid #8250df; }
.key.k-xy { border-top-color: #1f2328; } .key.k-e { border-top-color: #0969da; } .key.k-n { border-top-color: #1a7f37; }
.key.k-h { border-top-color: #d9480f; }
footer { color: var(--mute); font-size: 11px; margin-top: 20px; border-top: 1px solid var(--line); padding-top: 6px; }
@page { size: A4; margin: 12mm; }
@media print {
  body { max-width: none; padding: 0; font-size: 11px; }
  h2 { break-after: avoid; }
  section, table, svg, .verdict { break-inside: avoid; }
  .verdict { -webkit-print-color-adjust: exact; print-color-adjust: exact; }
  .cls, .big, .classbar .seg { -webkit-print-color-adjust: exact; print-color-adjust: exact; }
}
)CSS";

DtDictClass worstStationClass(const SurveyResult& r, bool xy) {
  DtDictClass w = DtDictClass::A;
  for (const auto& s : r.stations) w = worseClass(w, xy ? s.position.class_xy : s.position.class_z);
  return w;
}

DtDictClass headlineClass(const SurveyResult& r, const ClassLengths& L, bool xy) {
  if (const auto w = L.worst()) return *w;
  return r.stations.empty() ? DtDictClass::C : worstStationClass(r, xy);
}

std::size_t failedSteps(const ReportExtras& x) {
  return static_cast<std::size_t>(std::count_if(x.protocol.begin(), x.protocol.end(), [](const auto& c) { return !c.passed; }));
}

std::string protocolPhrase(const ReportExtras& x) {
  if (x.protocol.empty()) return "protocol not checked";
  const std::size_t n = failedSteps(x);
  if (n == 0) return "protocol: all " + std::to_string(x.protocol.size()) + " steps detected";
  return "protocol: " + std::to_string(n) + (n == 1 ? " step" : " steps") + " missing";
}

std::string spanOf(const SurveyResult& r) {
  if (r.epochs.empty()) return "no epoch";
  const UtcTime a = r.epochs.front().time, b = r.epochs.back().time;
  return a.iso8601Millis().substr(0, 10) + ", " + timeOfDay(a) + " to " + timeOfDay(b) + " UTC (" +
         num(b.secondsSince(a) / 60.0, 1) + " min)";
}

}  // namespace

std::optional<DtDictClass> ClassLengths::worst() const {
  if (c_m > 0) return DtDictClass::C;
  if (b_m > 0) return DtDictClass::B;
  if (a_m > 0) return DtDictClass::A;
  return std::nullopt;
}

NetworkClassLengths networkClassLengths(const SurveyResult& result) {
  NetworkClassLengths L;
  const auto add = [](ClassLengths& x, DtDictClass c, double m) {
    (c == DtDictClass::A ? x.a_m : c == DtDictClass::B ? x.b_m : x.c_m) += m;
  };
  for (const auto& line : resolveNetworkLines(result))
    for (std::size_t i = 1; i < line.stations.size(); ++i) {
      const SurveyedPosition& a = line.stations[i - 1]->position;
      const SurveyedPosition& b = line.stations[i]->position;
      const double m = std::hypot(b.E_m - a.E_m, b.N_m - a.N_m);
      add(L.xy, worseClass(a.class_xy, b.class_xy), m);
      add(L.z, worseClass(a.class_z, b.class_z), m);
    }
  return L;
}

std::string reportVerdict(const SurveyResult& result, const ReportExtras& extras) {
  const NetworkClassLengths L = networkClassLengths(result);
  return "Class " + letter(headlineClass(result, L.xy, true)) + " horizontally, " +
         letter(headlineClass(result, L.z, false)) + " vertically; " + protocolPhrase(extras);
}

std::string reportHtml(const SurveyResult& r, const ReportExtras& x) {
  const NetworkClassLengths L = networkClassLengths(r);
  const DtDictClass cxy = headlineClass(r, L.xy, true), cz = headlineClass(r, L.z, false);
  const std::size_t failed = failedSteps(x);
  const std::string name = x.survey && !x.survey->name.empty() ? x.survey->name : "survey";
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n"
    << "<title>Survey report: " << esc(name) << "</title>\n<style>" << kCss << "</style>\n</head>\n<body>\n";
  s << "<header><h1>Survey report: " << esc(name) << "</h1>\n<p class=\"sub\">" << esc(spanOf(r));
  if (x.survey) s << " &#183; " << esc(std::filesystem::path(x.survey->file).filename().string());
  s << " &#183; " << esc(x.software_version) << "</p>\n";
  s << "<div class=\"verdict v-" << letter(cxy) << "\" id=\"verdict\" data-class-xy=\""
    << letter(cxy) << "\" data-class-z=\"" << letter(cz) << "\" data-protocol-failed=\"" << failed << "\">\n"
    << "<span class=\"big cls-" << letter(cxy) << "\">" << letter(cxy) << "<small>horizontal</small></span>\n"
    << "<span class=\"big cls-" << letter(cz) << "\">" << letter(cz) << "<small>vertical</small></span>\n"
    << "<span class=\"big proto " << (failed == 0 && !x.protocol.empty() ? "p-ok\">&#10003;" : "p-bad\">" +
                                          (x.protocol.empty() ? std::string("?") : std::to_string(failed) + " &#10007;"))
    << "<small>protocol</small></span>\n"
    << "<div><div class=\"headline\" id=\"verdict-text\">" << esc(reportVerdict(r, x)) << "</div>\n"
    << "<p class=\"facts\">" << num(L.xy.total_m(), 1) << " m of network, " << r.stations.size() << " stations, "
    << r.epochs.size() << " GNSS epochs; class of the network = its worst segment (95 % bounds). Method "
    << esc(x.method) << ".</p>\n"
    << certificationLine(x) << "</div>\n</div>\n</header>\n";

  s << "<section><h2>Metres of network per class</h2>\n" << classSummary(L)
    << "<p class=\"note\">Each segment between consecutive stations takes the worse class of its two ends; a stretch "
       "walked out and back counts once.</p>\n</section>\n";
  s << "<section><h2>Protocol check</h2>\n" << protocolTable(x) << "</section>\n";
  s << "<section><h2>Trace</h2>\n" << tracePlot(r, x) << "</section>\n";
  s << "<section><h2>Accuracy along the trace</h2>\n" << accuracyPlot(r, x) << "</section>\n";
  s << "<section><h2>Stations</h2>\n" << stationsTable(r) << "<h3>Network segments</h3>\n" << segmentsTable(r)
    << "</section>\n";
  s << "<section><h2>Misclosures on known points</h2>\n" << misclosureTable(x) << "</section>\n";
  s << "<section><h2>Survey, calibrations and frame</h2>\n" << metadataTables(r, x) << "</section>\n";
  s << "<section><h2>Rejected data</h2>\n" << rejectedTables(x) << "</section>\n";
  if (!x.warnings.empty()) {
    s << "<section><h2>Warnings</h2><ul>\n";
    for (const auto& w : x.warnings) s << "<li>" << esc(w) << "</li>\n";
    s << "</ul></section>\n";
  }
  s << "<footer>Generated by " << esc(x.software_version) << ". DT-DICT classes: arr&#234;t&#233; of 15 February 2012, "
       "NF S70-003 (A &#8804; 0.40 m, 0.50 m for a flexible network; B &#8804; 1.50 m; C beyond).</footer>\n";
  s << "</body>\n</html>\n";
  return s.str();
}

void writeReportHtml(const std::filesystem::path& path, const SurveyResult& result, const ReportExtras& extras) {
  writeTextFile(path, reportHtml(result, extras));
}

}  // namespace trenchtrace::exporting
