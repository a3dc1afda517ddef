#pragma once
// Simulated calibration recordings: the phone held still in given attitudes (the simulator's
// SensorModel, with the thesis's error budget and known true constants), handled in between
// (shaken and turned to the next attitude), and a temporary folder for files.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/records.hpp"
#include "sim/androsensor_writer.hpp"
#include "sim/sensor_model.hpp"
#include "temp_dir.hpp"

namespace trenchtrace::calibration::testing {

inline std::string wmmPath() { return TRENCHTRACE_SHARED_DIR "/data/wmm/WMM2025.COF"; }

constexpr double kDeg = M_PI / 180.0;

// One still attitude: yaw = grid heading, pitch, roll (sim::TruthState's convention), seconds.
struct Hold {
  double yaw_deg = 0, pitch_deg = 0, roll_deg = 0, seconds = 10;
};

struct SimRecording {
  std::vector<SensorSample> samples;
  sim::PhoneTruth truth;
};

// Still holds separated by move_s of handling: a 2 Hz shake of 2 m/s2 while the attitude moves
// to the next hold. The pressure follows the simulator's barometer (height 0 here).
inline SimRecording recordHolds(const std::vector<Hold>& holds, const sim::PhoneSpec& phone, const sim::PhoneTruth& truth,
                                const sim::SiteField& site, UtcTime start, std::uint64_t seed, double move_s = 3.0) {
  SimRecording r;
  r.truth = truth;
  sim::SensorModel model(phone, truth, seed);
  const double dt = 1.0 / phone.sample_rate_hz;
  double t = 0;
  const auto emit = [&](const sim::TruthState& s) {
    r.samples.push_back(model.sample(start.plusSeconds(t), t, s, site));
    t += dt;
  };
  for (std::size_t k = 0; k < holds.size(); ++k) {
    const Hold& h = holds[k];
    sim::TruthState s;
    s.heading_grid_rad = std::fmod(h.yaw_deg + 360.0, 360.0) * kDeg;
    s.pitch_rad = h.pitch_deg * kDeg;
    s.roll_rad = h.roll_deg * kDeg;
    for (double end = t + h.seconds; t < end;) emit(s);
    if (k + 1 == holds.size()) break;
    const Hold& next = holds[k + 1];
    double dyaw = std::fmod(next.yaw_deg - h.yaw_deg + 540.0, 360.0) - 180.0;
    for (double t0 = t; t < t0 + move_s;) {
      const double w = (t - t0) / move_s;
      sim::TruthState m;
      m.phase = sim::Phase::Turn;
      m.heading_grid_rad = std::fmod((h.yaw_deg + w * dyaw) + 720.0, 360.0) * kDeg;
      m.pitch_rad = (h.pitch_deg + w * (next.pitch_deg - h.pitch_deg)) * kDeg;
      m.roll_rad = (h.roll_deg + w * (next.roll_deg - h.roll_deg)) * kDeg;
      m.aU_mps2 = 2.0 * std::sin(2 * M_PI * 2.0 * (t - t0));
      m.aE_mps2 = 1.0 * std::sin(2 * M_PI * 1.7 * (t - t0));
      emit(m);
    }
  }
  return r;
}

inline sim::SiteField siteField(double convergence_deg, double declination_deg, double total_uT, double inclination_deg,
                                double latitude_deg) {
  sim::SiteField f;
  f.convergence_rad = convergence_deg * kDeg;
  f.declination_rad = declination_deg * kDeg;
  f.horizontal_uT = total_uT * std::cos(inclination_deg * kDeg);
  f.down_uT = total_uT * std::sin(inclination_deg * kDeg);
  f.latitude_rad = latitude_deg * kDeg;
  return f;
}

// Writes samples as an AndroSensor CSV (what a crew brings), returns its path.
inline std::string writeAndroSensor(const std::string& path, const std::vector<SensorSample>& samples) {
  std::ofstream out(path, std::ios::binary);
  sim::AndroSensorWriter w(out);
  w.writeHeader();
  for (const SensorSample& s : samples)
    w.writeRow(s, {}, (s.time.unix_ns - samples.front().time.unix_ns) / 1'000'000);
  return path;
}

// tests/temp_dir.hpp's folder, its path as a string.
class TempDir {
 public:
  explicit TempDir(const std::string& /*name: the test's, for the reader*/) {}
  std::string file(const std::string& name) const { return dir_.file(name); }
  std::string path() const { return dir_.path().string(); }

 private:
  trenchtrace::testing::TempDir dir_;
};

}  // namespace trenchtrace::calibration::testing
