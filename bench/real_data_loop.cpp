#include "real_data_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "core/records.hpp"
#include "core/survey.hpp"
#include "geodesy/frame.hpp"
#include "io/recording.hpp"
#include "io/survey_file.hpp"
#include "pipeline/methods.hpp"
#include "pipeline/prepared_survey.hpp"

namespace fs = std::filesystem;

namespace trenchtrace::bench {
namespace {

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

// One line for a markdown cell: no '|' and no line breaks.
std::string cell(std::string s) {
  std::replace(s.begin(), s.end(), '|', '/');
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

// First and last position of a processed trace: the walk starts and ends at the same place.
struct Closure {
  std::size_t epochs = 0;
  double span_s = 0;
  double path_m = 0;  // horizontal length of the trace, epoch to epoch
  double dE_m = 0, dN_m = 0, dH_m = 0;  // last - first
  double h_min_m = 0, h_max_m = 0;
  double horizontal_m() const { return std::hypot(dE_m, dN_m); }
};

Closure closureOf(const std::vector<pipeline::PositionEstimate>& trace, double span_s) {
  Closure c;
  c.epochs = trace.size();
  c.span_s = span_s;
  if (trace.size() < 2) return c;
  c.h_min_m = c.h_max_m = trace.front().H_m;
  for (std::size_t i = 1; i < trace.size(); ++i) {
    c.path_m += std::hypot(trace[i].E_m - trace[i - 1].E_m, trace[i].N_m - trace[i - 1].N_m);
    c.h_min_m = std::min(c.h_min_m, trace[i].H_m);
    c.h_max_m = std::max(c.h_max_m, trace[i].H_m);
  }
  c.dE_m = trace.back().E_m - trace.front().E_m;
  c.dN_m = trace.back().N_m - trace.front().N_m;
  c.dH_m = trace.back().H_m - trace.front().H_m;
  return c;
}

std::string closureCells(const Closure& c) {
  return std::to_string(c.epochs) + " | " + fmt("%.0f", c.span_s) + " | " + fmt("%.0f", c.path_m) + " | " +
         fmt("%.2f", c.horizontal_m()) + " (" + fmt("%+.2f", c.dE_m) + ", " + fmt("%+.2f", c.dN_m) + ") | " +
         fmt("%+.2f", c.dH_m) + " | " + fmt("%.1f", c.h_max_m - c.h_min_m);
}

// The product's GNSS-only method on one recording's fixes, without the sensor-based preparation
// (segmentation, dead reckoning) that prepareSurvey needs: runGnssOnly reads only the epochs.
struct FixesOnly {
  std::string source;
  Closure closure;
  double accuracy_first_m = kNaN, accuracy_last_m = kNaN;  // the fixes' own 68 % radius
  double sigma_h_first_m = kNaN, sigma_h_last_m = kNaN;    // and vertical 1-sigma
  std::size_t sensor_samples = 0;
  std::string error;
};

FixesOnly gnssOnlyOnFixes(const std::string& source, const InputFile& input, const io::ReadOptions& options,
                          const Survey& survey) {
  FixesOnly f;
  f.source = source;
  try {
    const io::Recording r = io::readRecording(input, options);
    f.sensor_samples = r.sensors.samples.size();
    const auto& fixes = r.gnss.fixes;
    pipeline::PreparedSurvey p;
    p.survey = &survey;
    p.frame = geodesy::OutputFrame::create({survey.crs, survey.vertical_crs, survey.geoid_grid});
    for (const GnssFix& x : fixes) {
      if (!isPresent(x.h_ellipsoid_m)) continue;
      pipeline::GnssEpoch e;
      e.time = x.time;
      e.p = p.frame->fromGnss({x.lat_deg, x.lon_deg, x.h_ellipsoid_m}, x.time.decimalYear());
      p.epochs.push_back(e);
    }
    if (p.epochs.size() < 2) throw std::runtime_error("fewer than two fixes with a height");
    const pipeline::MethodOutput out = pipeline::runGnssOnly(p);
    f.closure = closureOf(out.epochs, p.epochs.back().time.secondsSince(p.epochs.front().time));
    f.accuracy_first_m = fixes.front().horizontal_accuracy_m;
    f.accuracy_last_m = fixes.back().horizontal_accuracy_m;
    f.sigma_h_first_m = fixes.front().sigma_h_m;
    f.sigma_h_last_m = fixes.back().sigma_h_m;
  } catch (const std::exception& e) {
    f.error = e.what();
  }
  return f;
}

// The rows of one survey file: one per method, or one for all when the preparation they share
// (read, frame, magnetic model, segmentation, stops) refuses the recording.
std::string methodRows(const fs::path& survey_json) {
  std::ostringstream md;
  const std::string name = "`" + survey_json.filename().string() + "`";
  std::string methods;
  for (const std::string& m : pipeline::methodNames()) methods += (methods.empty() ? "" : ", ") + m;
  try {
    const Survey survey = io::readSurveyFile(survey_json.string());
    const pipeline::PreparedSurvey prepared = pipeline::prepareSurvey(survey);
    const double span_s = prepared.epochs.back().time.secondsSince(prepared.epochs.front().time);
    for (const std::string& method : pipeline::methodNames()) {
      md << "| " << name << " | " << method << " | ";
      try {
        const Closure c = closureOf(pipeline::runMethod(method, prepared).epochs, span_s);
        md << "yes | " << closureCells(c) << " |\n";
      } catch (const std::exception& e) {
        md << "no: " << cell(e.what()) << " | | | | | | |\n";
      }
    }
  } catch (const std::exception& e) {
    md << "| " << name << " | all (" << methods << ") | no: " << cell(e.what()) << " | | | | | | |\n";
  }
  return md.str();
}

}  // namespace

std::string gnssLoggerLoopClosure(const fs::path& samples_dir, const std::vector<fs::path>& survey_files) {
  std::ostringstream md;
  const fs::path log = samples_dir / "gnsslogger" / "pixel7_walk_gnsslogger_v3.txt";
  const fs::path nmea = samples_dir / "gnsslogger" / "pixel7_walk_nmea.txt";
  md << "## Loop closure of the GnssLogger campus walk\n\n"
     << "`gnsslogger/pixel7_walk_gnsslogger_v3.txt` (Pixel 7, GnssLogger v3.0.6.4, SOURCES.md: a ~558 s,\n"
     << "~625 m walk on a campus that returns to its start). Truth: the first and last positions are the\n"
     << "same place, so the closure error (last - first position of the processed trace) should be 0.\n\n";

  // 1. Every method as `trenchtrace process SURVEY --method NAME` runs it.
  md << "### Every method through the product (`trenchtrace process SURVEY --method NAME`)\n\n"
     << "| survey file | method | runs | GNSS epochs | span (s) | trace length (m) | horizontal closure (m) (dE, dN) | vertical closure dH (m) | height range (m) |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const fs::path& f : survey_files) md << methodRows(f);

  // 2. GNSS only on the fixes alone, per source.
  md << "\n### GNSS only on the walk's fixes (`pipeline::runGnssOnly` without the sensor preparation)\n\n"
     << "| fixes | GNSS epochs | span (s) | trace length (m) | horizontal closure (m) (dE, dN) | vertical closure dH (m) | height range (m) | reported accuracy first / last (m): horizontal 68 % radius; vertical 1σ |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  std::size_t sensor_samples = 0;
  std::string survey_error;
  Survey survey;
  try {
    survey = io::readSurveyFile(survey_files.at(0).string());
  } catch (const std::exception& e) {
    survey_error = e.what();
  }
  if (survey_error.empty()) {
    io::ReadOptions gps, flp, nlp;
    flp.gnss_provider = "FLP";
    nlp.gnss_provider = "NLP";
    const std::vector<FixesOnly> rows = {
        gnssOnlyOnFixes("GnssLogger `Fix,GPS` (chipset, the reader's default)", {log.string(), "gnsslogger"}, gps, survey),
        gnssOnlyOnFixes("GnssLogger `Fix,FLP` (fused location provider)", {log.string(), "gnsslogger"}, flp, survey),
        gnssOnlyOnFixes("GnssLogger `Fix,NLP` (network location)", {log.string(), "gnsslogger"}, nlp, survey),
        gnssOnlyOnFixes("`pixel7_walk_nmea.txt` (GGA + RMC of the same walk)", {nmea.string(), "nmea"}, {}, survey)};
    for (const FixesOnly& f : rows) {
      if (!f.error.empty()) {
        md << "| " << f.source << " | failed: " << cell(f.error) << " | | | | | | |\n";
        continue;
      }
      const auto pair = [](double a, double b) {
        return isPresent(a) && isPresent(b) ? fmt("%.1f", a) + " / " + fmt("%.1f", b) : std::string("-");
      };
      md << "| " << f.source << " | " << closureCells(f.closure) << " | "
         << pair(f.accuracy_first_m, f.accuracy_last_m) << "; " << pair(f.sigma_h_first_m, f.sigma_h_last_m) << " |\n";
      sensor_samples = std::max(sensor_samples, f.sensor_samples);
    }
  } else {
    md << "| - | survey file: " << cell(survey_error) << " | | | | | | |\n";
  }
  md << "\nHow to read it:\n\n"
     << "- **No method runs through the product on this log**, and the preparation says why up front. The\n"
     << "  log holds " << sensor_samples << " motion-sensor samples in all (UncalAccel / UncalGyro / OrientationDeg, about one a\n"
     << "  minute): steps need the accelerometer at 5 Hz or more, so both surveys (`pixel7-walk.survey.json`, as\n"
     << "  walked, and `pixel7-walk-one-stop.survey.json`) are refused with the rate found. Every method, GNSS\n"
     << "  only included, goes through that preparation. Recorded at the walking rate, the walk would still\n"
     << "  stop at the magnetic model: it is from November 2023 and the shared WMM2025 starts in 2025 (there\n"
     << "  is no older model in ../shared).\n"
     << "- **Assumed in the survey files** (neither is a survey anyone made): START is the first GPS fix\n"
     << "  (37.4265080 N, 122.1737080 W, 23.67 m) projected to UTM 10N (EPSG:32610) by `cs2cs`, taken from\n"
     << "  the data and not surveyed; END is left unknown so that no method is closed onto START by\n"
     << "  construction; heights are ellipsoidal (NGF-IGN69 is for France only); operator 1.75 m, the\n"
     << "  thesis's step model, an uncalibrated phone (heading scale 1, offset 0). The product takes every\n"
     << "  output frame through ETRF2000 (docs/geodesy.md), which shifts every epoch by the same amount (under\n"
     << "  a metre here) and leaves a closure unchanged.\n"
     << "- **GNSS only, on the fixes alone** (`runGnssOnly` reads only the epochs): the chipset's fixes (GPS,\n"
     << "  and the NMEA GGA, the same solutions logged every 12 s instead of 6 s) miss the closure by\n"
     << "  3.5-3.7 m horizontally and 7.5-8.0 m vertically over a 614-624 m trace (0.6 % of the distance).\n"
     << "  The fixes' own accuracy covers the horizontal miss: the combined 68 % radius of the two ends is\n"
     << "  sqrt(4.2² + 3.6²) = 5.6 m. The vertical miss is 1.9 times the combined 1σ (sqrt(3.0² + 3.0²) = 4.2 m),\n"
     << "  at the edge of the reported 95 %. The GPS heights vary by 12.8 m along a walk on a campus; that is\n"
     << "  mostly GNSS error, but no terrain model was used to check it.\n"
     << "- **FLP** (Android's fused provider: GNSS with Wi-Fi, cell and the phone's own sensors) closes within\n"
     << "  0.7 m and 0.2 m. Its trace is smoothed, and its heights are about 22 m below the chipset's (Android\n"
     << "  does not document FLP's altitude reference). It is a better closure, but it is not the product's\n"
     << "  GNSS input and it is not independent of the phone's own dead reckoning. **NLP** (network\n"
     << "  location) wanders: 1704 m of trace for a 624 m walk. Its closure comes from where its two ends\n"
     << "  happen to fall, and its 0.00 m vertical closure is an artefact of its altitudes being coarsely\n"
     << "  quantised.\n"
     << "- **Other truth**: the ~625 m in SOURCES.md is the GPS trace's own length (624 m here), so it does\n"
     << "  not check anything independently. The walk follows no protocol (no stops, no known point, no step\n"
     << "  data), so it says nothing directly about class A. What it does show is that the phone's GNSS\n"
     << "  alone misses a closure by about 3.7 m horizontally and 8 m vertically after 9 minutes of walking:\n"
     << "  about ten times the class A bound, within the 2-15 m the thesis measured in motion (METHOD.md).\n\n";
  return md.str();
}

}  // namespace trenchtrace::bench
