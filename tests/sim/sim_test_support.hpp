#pragma once
// Helpers shared by the simulator tests: running a scenario into a fresh folder and reading the
// plain-text files back without the product's readers.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "sim/simulator.hpp"
#include "temp_dir.hpp"

namespace trenchtrace::sim::testing {

inline std::string wmmPath() { return TRENCHTRACE_SHARED_DIR "/data/wmm/WMM2025.COF"; }

// A folder of its own for one test (tests/temp_dir.hpp), removed when the test ends; a string,
// as the simulator takes its output folder.
class TempDir {
 public:
  explicit TempDir(const std::string& /*name: the test's, for the reader*/) : path_(dir_.path().string()) {}
  const std::string& path() const { return path_; }
  operator const std::string&() const { return path_; }

 private:
  trenchtrace::testing::TempDir dir_;
  std::string path_;
};

inline SimulationSpec thesisSpec(std::uint64_t seed) {
  SimulationSpec spec = thesisScenario(seed);
  spec.magnetic_model_path = wmmPath();
  return spec;
}

// The thesis scenario with everything random switched off but the phone's constant errors
// (biases, heading scale and offset): no noise, no GNSS error, no wobble or tilt, no gait
// variation, no quantisation, survey.json carrying the true calibration.
inline SimulationSpec noiseFreeSpec(std::uint64_t seed) {
  SimulationSpec spec = thesisSpec(seed);
  spec.gnss.enabled = false;
  spec.phone.noise = false;
  spec.phone.accelerometer.resolution_mps2 = 0;
  spec.walker.variation = false;
  spec.walker.wobble = false;
  spec.walker.hold_tilt_deg = 0;
  spec.calibration.perfect = true;
  return spec;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::vector<std::string> readLines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream ss(line);
  while (std::getline(ss, field, sep)) out.push_back(field);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

// truth.csv as rows of fields (header dropped).
struct TruthRow {
  std::string time_utc;
  double E = 0, N = 0, H = 0, heading_grid_deg = 0;
  std::string phase, station;
};

inline std::vector<TruthRow> readTruth(const std::string& path) {
  std::vector<TruthRow> rows;
  const auto lines = readLines(path);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = split(lines[i], ',');
    rows.push_back({f.at(0), std::stod(f.at(1)), std::stod(f.at(2)), std::stod(f.at(3)),
                    std::stod(f.at(4)), f.at(5), f.at(6)});
  }
  return rows;
}

// sensors.csv: the header's names and the rows' fields.
struct AndroCsv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw std::runtime_error("no column " + name);
  }
  double value(std::size_t row, const std::string& name) const {
    return std::stod(rows.at(row).at(column(name)));
  }
};

inline AndroCsv readAndroCsv(const std::string& path) {
  AndroCsv csv;
  const auto lines = readLines(path);
  csv.header = split(lines.at(0), ';');
  for (std::size_t i = 1; i < lines.size(); ++i) csv.rows.push_back(split(lines[i], ';'));
  return csv;
}

}  // namespace trenchtrace::sim::testing
