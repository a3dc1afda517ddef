// WMM2025 against the official test values of the WMM2025 technical report (all rows), and the
// .COF reader's errors.
#include "geodesy/magnetic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "temp_dir.hpp"

using trenchtrace::GeodesyError;
using trenchtrace::InputError;
using trenchtrace::geodesy::MagneticField;
using trenchtrace::geodesy::MagneticModel;

namespace {

const std::string kShared = TRENCHTRACE_SHARED_DIR;
const std::string kCof = kShared + "/data/wmm/WMM2025.COF";
const std::string kTable = kShared + "/data/wmm/WMM2025_TEST_VALUE_TABLE_FOR_REPORT.txt";
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

struct OfficialRow {
  double year, h_km, lat_deg, lon_deg, X, Y, Z, H, F, I_deg, D_deg;
  std::string text;
};

std::vector<OfficialRow> readOfficialTable() {
  std::ifstream in(kTable);
  std::vector<OfficialRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    OfficialRow r;
    s >> r.year >> r.h_km >> r.lat_deg >> r.lon_deg >> r.X >> r.Y >> r.Z >> r.H >> r.F >>
        r.I_deg >> r.D_deg;
    if (!s) continue;
    r.text = line;
    rows.push_back(r);
  }
  return rows;
}

// A file in this test process's own folder, removed at exit (a fixed name under /tmp would be
// shared with parallel runs and other users).
std::string writeTemp(const std::string& name, const std::string& content) {
  static const trenchtrace::testing::TempDir dir;
  return dir.write(name, content);
}

std::string cofText() {
  std::ifstream in(kCof);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(MagneticModel, LoadsHeader) {
  const auto model = MagneticModel::load(kCof);
  EXPECT_DOUBLE_EQ(model->epoch(), 2025.0);
  EXPECT_EQ(model->name(), "WMM-2025");
}

TEST(MagneticModel, MatchesEveryOfficialTestValue) {
  const auto rows = readOfficialTable();
  ASSERT_EQ(rows.size(), 12u) << "official table " << kTable;
  const auto model = MagneticModel::load(kCof);
  for (const auto& r : rows) {
    SCOPED_TRACE(r.text);
    const MagneticField f = model->at(r.lat_deg, r.lon_deg, r.h_km * 1000.0, r.year);
    EXPECT_NEAR(f.north_nT, r.X, 1.0);
    EXPECT_NEAR(f.east_nT, r.Y, 1.0);
    EXPECT_NEAR(f.down_nT, r.Z, 1.0);
    EXPECT_NEAR(f.horizontal_nT, r.H, 1.0);
    EXPECT_NEAR(f.total_nT, r.F, 1.0);
    EXPECT_NEAR(f.inclination_rad * kRadToDeg, r.I_deg, 0.01);
    EXPECT_NEAR(f.declination_rad * kRadToDeg, r.D_deg, 0.01);
  }
}

TEST(MagneticModel, RefusesDatesOutsideValidityUnlessAsked) {
  const auto model = MagneticModel::load(kCof);
  EXPECT_THROW(model->at(48.0, 0.2, 0.0, 2024.9), GeodesyError);
  EXPECT_THROW(model->at(48.0, 0.2, 0.0, 2030.1), GeodesyError);
  EXPECT_NO_THROW(model->at(48.0, 0.2, 0.0, 2030.0));
  const MagneticField f = model->at(48.0, 0.2, 0.0, 2031.0, /*allow_outside=*/true);
  EXPECT_TRUE(std::isfinite(f.declination_rad));
}

TEST(MagneticModel, CorruptLineGivesInputErrorWithLineNumber) {
  std::string text = cofText();
  // Line 4 (n=2, m=0): replace the g value with garbage.
  std::istringstream in(text);
  std::string out, line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    out += (no == 4 ? std::string("  2  0  -2556.x       0.0      -11.6        0.0") : line) + "\n";
  }
  const std::string path = writeTemp("bad.COF", out);
  try {
    MagneticModel::load(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4u) << e.what();
    EXPECT_EQ(e.file(), path);
  }
}

TEST(MagneticModel, TruncatedFileIsAnInputError) {
  const std::string text = cofText();
  const std::string path = writeTemp("trunc.COF", text.substr(0, text.size() / 2));
  EXPECT_THROW(MagneticModel::load(path), InputError);
}

TEST(MagneticModel, MissingFileIsAnInputError) {
  EXPECT_THROW(MagneticModel::load("/nonexistent/WMM.COF"), InputError);
}

TEST(MagneticModel, FindDefaultHonoursEnvironment) {
  setenv("TRENCHTRACE_WMM_COF", kCof.c_str(), 1);
  EXPECT_EQ(MagneticModel::findDefault(), kCof);
  setenv("TRENCHTRACE_WMM_COF", "/nonexistent/WMM.COF", 1);
  // The user's data folder is looked at too: point it at an empty one.
  const auto empty_data = std::filesystem::temp_directory_path() / ("tt-empty-xdg-" + std::to_string(getpid()));
  std::filesystem::create_directories(empty_data);
  setenv("XDG_DATA_HOME", empty_data.c_str(), 1);
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path("/");
  try {
    MagneticModel::findDefault();
    // /usr/share/trenchtrace may exist on an installed machine: then no error is right.
    EXPECT_TRUE(std::filesystem::exists("/usr/share/trenchtrace/WMM2025.COF"));
  } catch (const GeodesyError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/WMM.COF"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find((empty_data / "trenchtrace" / "WMM2025.COF").string()), std::string::npos);
  }
  std::filesystem::current_path(cwd);
  unsetenv("TRENCHTRACE_WMM_COF");
  unsetenv("XDG_DATA_HOME");
  std::filesystem::remove_all(empty_data);
}

TEST(MagneticModel, BadHeaderAndDuplicateCoefficientAreInputErrors) {
  const std::string text = cofText();
  const std::string body = text.substr(text.find('\n') + 1);
  try {
    MagneticModel::load(writeTemp("hdr.COF", "WMM-2025 2025.0\n" + body));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1u) << e.what();
    EXPECT_EQ(e.field(), "epoch");
  }
  // Line 3 repeated as line 4: (1, 1) twice.
  std::istringstream in(text);
  std::string out, line, line3;
  for (int no = 1; std::getline(in, line); ++no) {
    if (no == 3) line3 = line;
    out += (no == 4 ? line3 : line) + "\n";
  }
  try {
    MagneticModel::load(writeTemp("dup.COF", out));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4u) << e.what();
  }
}

TEST(MagneticModel, LeMansDeclinationIsSmallAndEastInThe2020s) {
  // Order-of-magnitude sanity at the thesis site (no published value at hand for this exact
  // point): declination in western France is a degree or two east in the mid 2020s (this model
  // gives +1.52 deg at 48.0 N 0.2 E, 2026.9), inclination ~ 63.5 deg.
  const auto model = MagneticModel::load(kCof);
  const MagneticField f = model->at(48.0, 0.2, 100.0, 2026.9);
  EXPECT_GT(f.declination_rad * kRadToDeg, -0.5);
  EXPECT_LT(f.declination_rad * kRadToDeg, 2.0);
  EXPECT_GT(f.inclination_rad * kRadToDeg, 62.0);
  EXPECT_LT(f.inclination_rad * kRadToDeg, 65.5);
  const MagneticField pole = model->at(90.0, 0.0, 0.0, 2026.0);
  EXPECT_TRUE(std::isfinite(pole.total_nT));
  EXPECT_NEAR(pole.inclination_rad * kRadToDeg, 88.0, 2.5);
}
