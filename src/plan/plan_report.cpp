#include "plan/plan_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

namespace trenchtrace::plan {
namespace {

using ojson = nlohmann::ordered_json;

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

std::string letter(DtDictClass c) { return std::string(1, classLetter(c)); }

std::string knownList(const Prediction& p) {
  std::string s;
  for (const auto& st : p.stations)
    if (st.known) s += (s.empty() ? "" : ", ") + st.id;
  return s.empty() ? "none" : s;
}

double aBound(const PlanRequest& plan) { return plan.flexible_network ? kClassABoundFlexible_m : kClassABoundRigid_m; }

ojson predictionJson(const Prediction& p) {
  ojson j;
  j["walked_m"] = p.walked_m;
  j["duration_s"] = p.duration_s;
  j["barometric_heights"] = p.barometric;
  j["known_points"] = ojson::array();
  for (const auto& s : p.stations)
    if (s.known) j["known_points"].push_back(s.id);
  j["epochs_error_m"] = {{"horizontal_p50", p.p50_xy_m}, {"horizontal_p95", p.p95_xy_m},
                         {"vertical_p50", p.p50_z_m}, {"vertical_p95", p.p95_z_m}};
  j["share_of_epochs"] = {{"true_class_a_xy", p.share_true_a_xy}, {"true_class_a_z", p.share_true_a_z},
                          {"claimed_class_a_xy", p.share_claimed_a_xy}, {"claimed_class_a_z", p.share_claimed_a_z}};
  j["stations"] = ojson::array();
  for (const auto& s : p.stations)
    j["stations"].push_back({{"id", s.id}, {"known", s.known}, {"E", s.E_m}, {"N", s.N_m}, {"H", s.H_m},
                             {"bound95_xy_m", s.bound95_xy_m}, {"bound95_z_m", s.bound95_z_m},
                             {"class_xy", letter(s.class_xy)}, {"class_z", letter(s.class_z)}});
  j["epochs"] = ojson::array();
  for (const auto& e : p.epochs)
    j["epochs"].push_back({{"t_s", e.t_s}, {"phase", e.phase}, {"E", e.E_m}, {"N", e.N_m},
                           {"bound95_xy_m", e.bound95_xy_m}, {"bound95_z_m", e.bound95_z_m},
                           {"class_xy", letter(e.class_xy)}, {"class_z", letter(e.class_z)}});
  j["warnings"] = p.warnings;
  return j;
}

std::string classColour(DtDictClass c) {
  switch (c) {
    case DtDictClass::A: return "#1a9850";
    case DtDictClass::B: return "#f39c12";
    default: return "#d73027";
  }
}

}  // namespace

std::string planSummaryText(const PlanRequest& plan, const KnownPointAdvice& advice) {
  const Prediction& p = advice.as_planned;
  std::ostringstream o;
  o << "plan: " << plan.spec.name << "\n"
    << "  " << format("%.0f m walked", p.walked_m) << ", " << format("about %.0f min", p.duration_s / 60.0)
    << " with the protocol, known points: " << knownList(p) << "\n"
    << "  predicted with method best (95 % bounds; class A <= " << format("%.2f m", aBound(plan)) << "):\n"
    << "    station  bound XY  class XY  bound Z  class Z\n";
  for (const auto& s : p.stations) {
    char line[160];
    if (s.known)
      std::snprintf(line, sizeof line, "    %-7s  known\n", s.id.c_str());
    else
      std::snprintf(line, sizeof line, "    %-7s  %6.2f m  %-8s  %5.2f m  %s\n", s.id.c_str(), s.bound95_xy_m,
                    letter(s.class_xy).c_str(), s.bound95_z_m, letter(s.class_z).c_str());
    o << line;
  }
  char line[320];
  std::snprintf(line, sizeof line,
                "  expected error over the walk's epochs: horizontal p50 %.2f m, p95 %.2f m; vertical p50 %.2f m, "
                "p95 %.2f m\n  epochs class A: %.0f %% XY, %.0f %% Z truly; the survey would claim %.0f %% XY, %.0f %% Z\n",
                p.p50_xy_m, p.p95_xy_m, p.p50_z_m, p.p95_z_m, 100 * p.share_true_a_xy, 100 * p.share_true_a_z,
                100 * p.share_claimed_a_xy, 100 * p.share_claimed_a_z);
  o << line;
  if (!p.barometric) o << "  no barometer: heights from GNSS, class C vertically\n";
  if (p.allStationsClassA()) {
    o << "  advice: every station is class A horizontally as planned\n";
  } else if (advice.steps.empty()) {
    o << "  advice: class A is not reachable horizontally everywhere, and no single extra known point helps"
      << (plan.max_added_known_points == 0 ? " (advice off)" : "") << "\n";
  } else {
    o << "  advice: add known points, in this order:\n";
    for (const auto& s : advice.steps) {
      std::snprintf(line, sizeof line, "    %-7s -> %d station(s) class A, worst bound %.2f m\n", s.station.c_str(),
                    s.stations_class_a, s.worst_bound95_xy_m);
      o << line;
    }
    o << (advice.class_a_everywhere ? "  with them every station is class A horizontally\n"
                                    : "  even with them class A is not reached everywhere: shorten the legs between known points\n");
  }
  return o.str();
}

std::string planJson(const PlanRequest& plan, const KnownPointAdvice& advice) {
  ojson j;
  j["name"] = plan.spec.name;
  j["method"] = "best";
  j["class_a_bound_m"] = aBound(plan);
  j["flexible_network"] = plan.flexible_network;
  j["calibration"] = {{"sigma_heading_offset_deg", plan.spec.calibration.heading_offset_sigma_deg},
                      {"sigma_heading_scale", plan.spec.calibration.heading_scale_sigma},
                      {"sigma_step_scale", plan.spec.calibration.step_model_sigma}};
  j["known_point_accuracy"] = {{"sigma_xy_m", plan.spec.control.sigma_xy_m}, {"sigma_H_m", plan.spec.control.sigma_H_m}};
  j["as_planned"] = predictionJson(advice.as_planned);
  j["advice"] = {{"max_known_points", plan.max_added_known_points},
                 {"class_a_everywhere", advice.class_a_everywhere}, {"add_known_points", ojson::array()}};
  for (const auto& s : advice.steps)
    j["advice"]["add_known_points"].push_back(
        {{"station", s.station}, {"stations_class_a", s.stations_class_a}, {"worst_bound95_xy_m", s.worst_bound95_xy_m}});
  if (!advice.steps.empty()) j["with_advice"] = predictionJson(advice.with_advice);
  return j.dump(2) + "\n";
}

std::string planSvg(const PlanRequest& plan, const KnownPointAdvice& advice) {
  const Prediction& p = advice.as_planned;
  const double W = 1000, H = 520, map_w = 480, pad = 40;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << ' '
    << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  // Left: the route in plan view, each epoch's position coloured by its predicted class.
  double e0 = 1e300, e1 = -1e300, n0 = 1e300, n1 = -1e300;
  for (const auto& st : p.stations) e0 = std::min(e0, st.E_m), e1 = std::max(e1, st.E_m), n0 = std::min(n0, st.N_m), n1 = std::max(n1, st.N_m);
  const double span = std::max({e1 - e0, n1 - n0, 1.0});
  const double k = (map_w - 2 * pad) / span;
  const auto X = [&](double E) { return pad + (E - e0) * k + 0.5 * ((map_w - 2 * pad) - (e1 - e0) * k); };
  const auto Y = [&](double N) { return H - pad - (N - n0) * k - 0.5 * ((H - 2 * pad - 20) - (n1 - n0) * k); };
  s << "<text x=\"" << pad << "\" y=\"24\" font-size=\"14\" font-weight=\"bold\">Route (grid north up), predicted class XY as planned</text>\n";
  for (std::size_t i = 1; i < p.epochs.size(); ++i) {
    const auto &a = p.epochs[i - 1], &b = p.epochs[i];
    s << "<line x1=\"" << X(a.E_m) << "\" y1=\"" << Y(a.N_m) << "\" x2=\"" << X(b.E_m) << "\" y2=\"" << Y(b.N_m)
      << "\" stroke=\"" << classColour(b.class_xy) << "\" stroke-width=\"4\" stroke-linecap=\"round\"/>\n";
  }
  for (const auto& st : p.stations) {
    const bool advised = std::any_of(advice.steps.begin(), advice.steps.end(), [&](const auto& a) { return a.station == st.id; });
    const double x = X(st.E_m), y = Y(st.N_m);
    if (st.known)
      s << "<path d=\"M" << x << ' ' << y - 8 << " L" << x + 7 << ' ' << y + 5 << " L" << x - 7 << ' ' << y + 5
        << " Z\" fill=\"black\"/>\n";
    else
      s << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"5\" fill=\"" << classColour(st.class_xy)
        << "\" stroke=\"black\"/>\n";
    if (advised) s << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"10\" fill=\"none\" stroke=\"#2c7bb6\" stroke-width=\"2\"/>\n";
    s << "<text x=\"" << x + 9 << "\" y=\"" << y - 8 << "\">" << st.id
      << (st.known ? " (known)" : " " + format("%.2f m", st.bound95_xy_m)) << (advised ? " - advised known point" : "")
      << "</text>\n";
  }
  s << "<text x=\"" << pad << "\" y=\"" << H - 12 << "\">green A, orange B, red C; triangle: known; blue ring: advised</text>\n";

  // Right: the 95 % horizontal bound along the walk.
  const double gx = map_w + 60, gw = W - gx - 20, gy = 50, gh = H - gy - 70;
  double t_max = 1, b_max = 1.6;
  for (const auto& e : p.epochs) t_max = std::max(t_max, e.t_s), b_max = std::max(b_max, e.bound95_xy_m);
  b_max = std::min(b_max * 1.05, 10.0);
  const auto TX = [&](double t) { return gx + t / t_max * gw; };
  const auto BY = [&](double b) { return gy + gh - std::min(b, b_max) / b_max * gh; };
  s << "<text x=\"" << gx << "\" y=\"24\" font-size=\"14\" font-weight=\"bold\">95 % horizontal bound along the walk (m)</text>\n"
    << "<rect x=\"" << gx << "\" y=\"" << gy << "\" width=\"" << gw << "\" height=\"" << gh << "\" fill=\"none\" stroke=\"#888\"/>\n";
  for (const double level : {aBound(plan), kClassBBound_m})
    s << "<line x1=\"" << gx << "\" y1=\"" << BY(level) << "\" x2=\"" << gx + gw << "\" y2=\"" << BY(level)
      << "\" stroke=\"#888\" stroke-dasharray=\"4 3\"/><text x=\"" << gx + gw - 4 << "\" y=\"" << BY(level) - 4
      << "\" text-anchor=\"end\" fill=\"#555\">" << (level < 1 ? "class A " : "class B ") << format("%.2f", level) << "</text>\n";
  const auto curve = [&](const Prediction& q, const char* colour, const char* dash) {
    s << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\"" << dash << " points=\"";
    for (const auto& e : q.epochs) s << TX(e.t_s) << ',' << BY(e.bound95_xy_m) << ' ';
    s << "\"/>\n";
  };
  curve(p, "black", "");
  if (!advice.steps.empty()) curve(advice.with_advice, "#2c7bb6", " stroke-dasharray=\"6 3\"");
  for (int i = 0; i <= 4; ++i) {
    const double b = b_max * i / 4;
    s << "<text x=\"" << gx - 6 << "\" y=\"" << BY(b) + 4 << "\" text-anchor=\"end\">" << format("%.1f", b) << "</text>\n";
  }
  const double minutes = t_max / 60, tick = minutes > 40 ? 10 : minutes > 15 ? 5 : minutes > 6 ? 2 : 1;
  for (double m = 0; m <= minutes + 1e-9; m += tick)
    s << "<text x=\"" << TX(60 * m) << "\" y=\"" << gy + gh + 14 << "\" text-anchor=\"middle\">" << format("%.0f", m) << "</text>\n";
  s << "<text x=\"" << gx + gw / 2 << "\" y=\"" << gy + gh + 30 << "\" text-anchor=\"middle\">time since the start (min; total "
    << format("%.0f", t_max / 60) << ")</text>\n"
    << "<text x=\"" << gx << "\" y=\"" << H - 12 << "\">black: as planned; blue dashed: with the advised known points</text>\n"
    << "</svg>\n";
  return s.str();
}

}  // namespace trenchtrace::plan
