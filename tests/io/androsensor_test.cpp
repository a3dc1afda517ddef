// AndroSensor CSV reader. Inputs are hand-written in the app's layout; expected values are the
// ones typed in them (times checked against `date -u -d '2022-10-02 18:09:00' +%s` = 1664734140).
#include "io/androsensor.hpp"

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

using trenchtrace::InputError;
using trenchtrace::UtcTime;
using trenchtrace::io::AndroSensorData;
using trenchtrace::io::AndroSensorOptions;
using trenchtrace::io::readAndroSensor;
using trenchtrace::io::readAndroSensorFile;

namespace {

const std::string kFile = "record_AndroSensor.csv";
constexpr std::int64_t kT0Ms = 1664734140359;  // 2022-10-02 18:09:00:359 as UTC

// The full header, as the app writes it (note the trailing spaces and the non-ASCII units).
const std::string kFullHeader =
    "ACCELEROMETER X (m/s²);ACCELEROMETER Y (m/s²);ACCELEROMETER Z (m/s²);"
    "GRAVITY X (m/s²);GRAVITY Y (m/s²);GRAVITY Z (m/s²);"
    "LINEAR ACCELERATION X (m/s²);LINEAR ACCELERATION Y (m/s²);LINEAR ACCELERATION Z (m/s²);"
    "GYROSCOPE X (rad/s);GYROSCOPE Y (rad/s);GYROSCOPE Z (rad/s);LIGHT (lux);"
    "MAGNETIC FIELD X (μT);MAGNETIC FIELD Y (μT);MAGNETIC FIELD Z (μT);"
    "ORIENTATION Z (azimuth °);ORIENTATION X (pitch °);ORIENTATION Y (roll °);PROXIMITY (i);"
    "ATMOSPHERIC PRESSURE (hPa);SOUND LEVEL (dB);LOCATION Latitude : ;LOCATION Longitude : ;"
    "LOCATION Altitude ( m);LOCATION Altitude-google ( m);"
    "LOCATION Altitude-atmospheric pressure ( m);LOCATION Speed ( Kmh);LOCATION Accuracy ( m);"
    "LOCATION ORIENTATION (°);Satellites in range;Time since start in ms ;YYYY-MO-DD HH-MI-SS_SSS\n";

const std::string kFullRows =
    "0.123;-0.456;9.789;0.1;0.2;9.7;0.01;0.02;0.03;0.0011;-0.0022;0.0033;120;12.5;-30.25;-40.125;"
    "123.4;-5.5;2.25;5;1013.25;45.6;48.8566;2.3522;95.5;50.1;96.2;0;3.9;0;9 / 20;0;"
    "2022-10-02 18:09:00:359\n"
    "0.2;-0.5;9.8;0.1;0.2;9.7;0.01;0.02;0.03;0.001;-0.002;0.003;121;12.6;-30.2;-40.1;"
    "124;-5;2;5;1013.2;45;48.8566;2.3522;95.5;50.1;96.2;0;3.9;0;9 / 20;50;"
    "2022-10-02 18:09:00:409\n"
    "0.3;-0.6;9.9;0.1;0.2;9.7;0.01;0.02;0.03;0.002;-0.003;0.004;122;12.7;-30.1;-40;"
    "125;-4;1;5;1013.1;44;48.8567;2.3523;96;50.1;96.2;1.2;4.5;90;10;100;"
    "2022-10-02 18:09:00:459\n";

// Accelerometer and wall clock only: the least an AndroSensor file may have.
const std::string kMinimalHeader =
    "ACCELEROMETER X (m/s²);ACCELEROMETER Y (m/s²);ACCELEROMETER Z (m/s²);"
    "YYYY-MO-DD HH-MI-SS_SSS\n";

AndroSensorData readText(const std::string& text, const AndroSensorOptions& options = {}) {
  std::istringstream in(text);
  return readAndroSensor(in, kFile, options);
}

InputError inputErrorOf(const std::string& text) {
  try {
    readText(text);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return InputError("", 0, "", "none thrown");
}

std::int64_t unixMs(UtcTime t) { return t.unix_ns / 1'000'000; }

}  // namespace

TEST(AndroSensor, FullHeaderDecodesEveryUsedField) {
  const AndroSensorData data = readText(kFullHeader + kFullRows);
  const auto& samples = data.sensors.samples;
  ASSERT_EQ(samples.size(), 3u);
  const auto& s = samples[0];
  EXPECT_EQ(s.time.unix_ns, kT0Ms * 1'000'000);
  EXPECT_EQ(s.time.iso8601Millis(), "2022-10-02T18:09:00.359Z");
  EXPECT_EQ(s.accel_body_mps2.x, 0.123);
  EXPECT_EQ(s.accel_body_mps2.y, -0.456);
  EXPECT_EQ(s.accel_body_mps2.z, 9.789);
  EXPECT_EQ(s.gyro_body_radps.x, 0.0011);
  EXPECT_EQ(s.gyro_body_radps.y, -0.0022);
  EXPECT_EQ(s.gyro_body_radps.z, 0.0033);
  EXPECT_EQ(s.mag_body_uT.x, 12.5);
  EXPECT_EQ(s.mag_body_uT.y, -30.25);
  EXPECT_EQ(s.mag_body_uT.z, -40.125);
  EXPECT_EQ(s.azimuth_mag_deg, 123.4);
  EXPECT_EQ(s.pitch_deg, -5.5);
  EXPECT_EQ(s.roll_deg, 2.25);
  EXPECT_EQ(s.pressure_hPa, 1013.25);
  EXPECT_EQ(unixMs(samples[1].time), kT0Ms + 50);
  EXPECT_EQ(unixMs(samples[2].time), kT0Ms + 100);
  EXPECT_EQ(samples[2].accel_body_mps2.z, 9.9);
  EXPECT_EQ(samples[2].azimuth_mag_deg, 125.0);

  // Rows 1 and 2 repeat one location; row 3 brings a new one.
  const auto& fixes = data.locations.fixes;
  ASSERT_EQ(fixes.size(), 2u);
  EXPECT_EQ(unixMs(fixes[0].time), kT0Ms);
  EXPECT_EQ(fixes[0].lat_deg, 48.8566);
  EXPECT_EQ(fixes[0].lon_deg, 2.3522);
  EXPECT_EQ(fixes[0].h_ellipsoid_m, 95.5);
  EXPECT_EQ(fixes[0].horizontal_accuracy_m, 3.9);
  EXPECT_EQ(fixes[0].satellites, 9);
  EXPECT_EQ(fixes[0].source, "AndroSensor");
  EXPECT_EQ(unixMs(fixes[1].time), kT0Ms + 100);
  EXPECT_EQ(fixes[1].lat_deg, 48.8567);
  EXPECT_EQ(fixes[1].horizontal_accuracy_m, 4.5);
  EXPECT_EQ(fixes[1].satellites, 10);

  const auto& tally = data.sensors.tally;
  EXPECT_EQ(tally.file, kFile);
  EXPECT_EQ(tally.format, "androsensor");
  EXPECT_EQ(tally.lines, 4u);
  EXPECT_EQ(tally.records, 3u);
  EXPECT_EQ(tally.skippedTotal(), 0u);
  EXPECT_TRUE(tally.notes.empty()) << tally.notes.front();  // every column is known
  EXPECT_EQ(data.locations.tally.records, 2u);
  EXPECT_EQ(data.locations.tally.format, "androsensor");
}

TEST(AndroSensor, WallClockOffsetIsRemoved) {
  AndroSensorOptions cest;
  cest.wall_clock_utc_offset_min = 120;  // phone on Paris summer time: local = UTC + 2 h
  const AndroSensorData data = readText(kFullHeader + kFullRows, cest);
  ASSERT_EQ(data.sensors.samples.size(), 3u);
  EXPECT_EQ(data.sensors.samples[0].time.iso8601Millis(), "2022-10-02T16:09:00.359Z");
  EXPECT_EQ(unixMs(data.sensors.samples[0].time), kT0Ms - 7'200'000);
  EXPECT_EQ(data.locations.fixes[0].time, data.sensors.samples[0].time);

  AndroSensorOptions west;
  west.wall_clock_utc_offset_min = -210;  // UTC-3:30
  const AndroSensorData d2 = readText(kMinimalHeader + "1;2;3;2022-10-02 22:00:00:001\n", west);
  EXPECT_EQ(d2.sensors.samples.at(0).time.iso8601Millis(), "2022-10-03T01:30:00.001Z");
}

TEST(AndroSensor, HeaderVariantsAreRecognised) {
  // BOM, Excel's "sep=;" line, CRLF, lower case, extra and trailing spaces, "m/s^2", "uT", an
  // unknown column, columns in another order.
  const std::string text =
      "\xEF\xBB\xBFsep=;\r\n"
      "  yyyy-mo-dd  hh-mi-ss_sss ;Magnetic Field Z (uT);accelerometer z (m/s^2) ;"
      "BATTERY Level (%);ACCELEROMETER  X ( m/s^2 );ACCELEROMETER Y (m/s2);"
      "MAGNETIC FIELD X (µT);MAGNETIC FIELD Y (μT);Orientation Z (Azimuth °);Gyroscope X (rad/s) \r\n"
      "2022-10-02 18:09:00:359;-40;9.5;77;0.5;-0.25;10;20;271.5;0.125\r\n";
  const AndroSensorData data = readText(text);
  ASSERT_EQ(data.sensors.samples.size(), 1u);
  const auto& s = data.sensors.samples[0];
  EXPECT_EQ(unixMs(s.time), kT0Ms);
  EXPECT_EQ(s.accel_body_mps2.x, 0.5);
  EXPECT_EQ(s.accel_body_mps2.y, -0.25);
  EXPECT_EQ(s.accel_body_mps2.z, 9.5);
  EXPECT_EQ(s.mag_body_uT.x, 10.0);
  EXPECT_EQ(s.mag_body_uT.y, 20.0);
  EXPECT_EQ(s.mag_body_uT.z, -40.0);
  EXPECT_EQ(s.azimuth_mag_deg, 271.5);
  EXPECT_EQ(s.gyro_body_radps.x, 0.125);
  EXPECT_TRUE(std::isnan(s.gyro_body_radps.y));
  const auto& tally = data.sensors.tally;
  EXPECT_EQ(tally.lines, 3u);
  ASSERT_EQ(tally.notes.size(), 1u);
  EXPECT_NE(tally.notes[0].find("unknown columns"), std::string::npos) << tally.notes[0];
  EXPECT_NE(tally.notes[0].find("BATTERY Level (%)"), std::string::npos) << tally.notes[0];
}

TEST(AndroSensor, TrailingSemicolonsAreTolerated) {
  // On the header and rows alike (an empty last column), or on the rows only.
  const AndroSensorData both = readText(
      "ACCELEROMETER X (m/s²);ACCELEROMETER Y (m/s²);ACCELEROMETER Z (m/s²);"
      "YYYY-MO-DD HH-MI-SS_SSS;\n1;2;3;2022-10-02 18:09:00:359;\n");
  ASSERT_EQ(both.sensors.samples.size(), 1u);
  EXPECT_EQ(both.sensors.samples[0].accel_body_mps2.z, 3.0);
  EXPECT_TRUE(both.sensors.tally.notes.empty());
  const AndroSensorData rows_only = readText(kMinimalHeader + "1;2;3;2022-10-02 18:09:00:359;\n");
  ASSERT_EQ(rows_only.sensors.samples.size(), 1u);
  EXPECT_EQ(rows_only.sensors.samples[0].accel_body_mps2.x, 1.0);
}

TEST(AndroSensor, WrongUnitOfAKnownColumnIsAnError) {
  const InputError e = inputErrorOf(
      "ACCELEROMETER X (g);ACCELEROMETER Y (g);ACCELEROMETER Z (g);YYYY-MO-DD HH-MI-SS_SSS\n");
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.field(), "ACCELEROMETER X (g)");
}

TEST(AndroSensor, MissingOptionalColumnsStayNaN) {
  const AndroSensorData data = readText(kMinimalHeader + "1;2;3;2022-10-02 18:09:00:359\n");
  ASSERT_EQ(data.sensors.samples.size(), 1u);
  const auto& s = data.sensors.samples[0];
  EXPECT_TRUE(s.accel_body_mps2.present());
  EXPECT_FALSE(s.gyro_body_radps.present());
  EXPECT_TRUE(std::isnan(s.gyro_body_radps.x));
  EXPECT_TRUE(std::isnan(s.mag_body_uT.z));
  EXPECT_TRUE(std::isnan(s.azimuth_mag_deg));
  EXPECT_TRUE(std::isnan(s.pitch_deg));
  EXPECT_TRUE(std::isnan(s.roll_deg));
  EXPECT_TRUE(std::isnan(s.pressure_hPa));
  EXPECT_TRUE(data.locations.fixes.empty());
}

TEST(AndroSensor, NaNAndEmptyFieldsStayNaNAndKeepTheRow) {
  const std::string text =
      "ACCELEROMETER X (m/s²);ACCELEROMETER Y (m/s²);ACCELEROMETER Z (m/s²);GYROSCOPE X (rad/s);"
      "ATMOSPHERIC PRESSURE (hPa);YYYY-MO-DD HH-MI-SS_SSS\n"
      "1;NaN;3;;1000;2022-10-02 18:09:00:359\n"
      ";;; nan ;NaN;2022-10-02 18:09:00:409\n";
  const AndroSensorData data = readText(text);
  ASSERT_EQ(data.sensors.samples.size(), 2u);
  EXPECT_EQ(data.sensors.samples[0].accel_body_mps2.x, 1.0);
  EXPECT_TRUE(std::isnan(data.sensors.samples[0].accel_body_mps2.y));
  EXPECT_EQ(data.sensors.samples[0].accel_body_mps2.z, 3.0);
  EXPECT_TRUE(std::isnan(data.sensors.samples[0].gyro_body_radps.x));
  EXPECT_EQ(data.sensors.samples[0].pressure_hPa, 1000.0);
  EXPECT_TRUE(std::isnan(data.sensors.samples[1].accel_body_mps2.x));
  EXPECT_TRUE(std::isnan(data.sensors.samples[1].gyro_body_radps.x));
  EXPECT_TRUE(std::isnan(data.sensors.samples[1].pressure_hPa));
  EXPECT_EQ(data.sensors.tally.skippedTotal(), 0u);
}

TEST(AndroSensor, MissingAccelerometerIsAnErrorNamingTheColumn) {
  const InputError e = inputErrorOf(
      "GYROSCOPE X (rad/s);GYROSCOPE Y (rad/s);GYROSCOPE Z (rad/s);YYYY-MO-DD HH-MI-SS_SSS\n"
      "0.1;0.2;0.3;2022-10-02 18:09:00:359\n");
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.field(), "ACCELEROMETER X (m/s²)");
  EXPECT_EQ(e.message(), "missing required column");
  EXPECT_NE(std::string(e.what()).find("ACCELEROMETER X"), std::string::npos);

  const InputError z = inputErrorOf(
      "ACCELEROMETER X (m/s²);ACCELEROMETER Y (m/s²);YYYY-MO-DD HH-MI-SS_SSS\n");
  EXPECT_EQ(z.field(), "ACCELEROMETER Z (m/s²)");
}

TEST(AndroSensor, MissingWallClockIsAnError) {
  const InputError e = inputErrorOf(
      "ACCELEROMETER X (m/s²);ACCELEROMETER Y (m/s²);ACCELEROMETER Z (m/s²);"
      "Time since start in ms \n1;2;3;0\n");
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.field(), "YYYY-MO-DD HH-MI-SS_SSS");
  EXPECT_NE(e.message().find("no absolute time column"), std::string::npos);
}

TEST(AndroSensor, TruncatedLastRowIsSkippedAndCounted) {
  const std::string text = kMinimalHeader +
                           "1;2;3;2022-10-02 18:09:00:359\n"
                           "4;5;6;2022-10-02 18:09:00:409\n"
                           "7;8";  // the app was killed mid-write
  const AndroSensorData data = readText(text);
  EXPECT_EQ(data.sensors.samples.size(), 2u);
  EXPECT_EQ(data.sensors.tally.lines, 4u);
  EXPECT_EQ(data.sensors.tally.records, 2u);
  ASSERT_EQ(data.sensors.tally.skipped.count("truncated row"), 1u);
  EXPECT_EQ(data.sensors.tally.skipped.at("truncated row"), 1u);
  ASSERT_FALSE(data.sensors.tally.notes.empty());
  EXPECT_NE(data.sensors.tally.notes[0].find(":4: truncated row"), std::string::npos);
}

TEST(AndroSensor, WrongFieldCountBeforeTheLastLineIsAnError) {
  const InputError e = inputErrorOf(kMinimalHeader +
                                    "1;2;3;2022-10-02 18:09:00:359\n"
                                    "4;5;2022-10-02 18:09:00:409\n"
                                    "7;8;9;2022-10-02 18:09:00:459\n");
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.message(), "row has 3 fields, header has 4");
}

TEST(AndroSensor, BadNumberMidFileNamesLineAndColumn) {
  const std::string header =
      "ACCELEROMETER X (m/s²);ACCELEROMETER Y (m/s²);ACCELEROMETER Z (m/s²);GYROSCOPE Y (rad/s);"
      "YYYY-MO-DD HH-MI-SS_SSS\n";
  const InputError e = inputErrorOf(header +
                                    "1;2;3;0.1;2022-10-02 18:09:00:359\n"
                                    "1;2;3;0.1x;2022-10-02 18:09:00:409\n"
                                    "1;2;3;0.1;2022-10-02 18:09:00:459\n");
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.field(), "GYROSCOPE Y (rad/s)");
  const std::string what = e.what();
  EXPECT_NE(what.find(kFile + ":3:"), std::string::npos) << what;
  EXPECT_NE(what.find("GYROSCOPE Y (rad/s)"), std::string::npos) << what;

  // A decimal comma is a bad value, not a crash nor a silent truncation to the integer part.
  const InputError comma = inputErrorOf(header + "1;2;9,81;0.1;2022-10-02 18:09:00:359\n");
  EXPECT_EQ(comma.line(), 2u);
  EXPECT_EQ(comma.field(), "ACCELEROMETER Z (m/s²)");
  EXPECT_NE(comma.message().find("decimal comma"), std::string::npos) << comma.message();
}

TEST(AndroSensor, BadTimeIsAnError) {
  const InputError e = inputErrorOf(kMinimalHeader + "1;2;3;2022-13-02 18:09:00:359\n");
  EXPECT_EQ(e.line(), 2u);
  EXPECT_EQ(e.field(), "YYYY-MO-DD HH-MI-SS_SSS");
}

TEST(AndroSensor, TimeGoingBackwardsIsAnError) {
  const InputError e = inputErrorOf(kMinimalHeader +
                                    "1;2;3;2022-10-02 18:09:00:359\n"
                                    "1;2;3;2022-10-02 18:09:00:409\n"
                                    "1;2;3;2022-10-02 18:08:59:999\n");
  EXPECT_EQ(e.line(), 4u);
  EXPECT_EQ(e.field(), "YYYY-MO-DD HH-MI-SS_SSS");
  EXPECT_EQ(e.message(),
            "time goes backwards from 2022-10-02T18:09:00.409Z to 2022-10-02T18:08:59.999Z");
}

TEST(AndroSensor, DuplicateTimeIsSkippedAndCounted) {
  const AndroSensorData data = readText(kMinimalHeader +
                                        "1;2;3;2022-10-02 18:09:00:359\n"
                                        "4;5;6;2022-10-02 18:09:00:359\n"
                                        "7;8;9;2022-10-02 18:09:00:409\n");
  ASSERT_EQ(data.sensors.samples.size(), 2u);
  EXPECT_EQ(data.sensors.samples[0].accel_body_mps2.x, 1.0);  // the first of the pair is kept
  EXPECT_EQ(data.sensors.samples[1].accel_body_mps2.x, 7.0);
  EXPECT_EQ(data.sensors.tally.skipped.at("duplicate time"), 1u);
  EXPECT_EQ(data.sensors.tally.lines, 4u);
}

TEST(AndroSensor, RepeatedLocationsBecomeOneFixEach) {
  const std::string header =
      "ACCELEROMETER X (m/s²);ACCELEROMETER Y (m/s²);ACCELEROMETER Z (m/s²);LOCATION Latitude : ;"
      "LOCATION Longitude : ;LOCATION Altitude ( m);LOCATION Accuracy ( m);"
      "YYYY-MO-DD HH-MI-SS_SSS\n";
  const std::string rows =
      "0;0;9.8;0;0;0;0;2022-10-02 18:09:00:000\n"          // no fix yet: 0,0
      "0;0;9.8;NaN;NaN;NaN;NaN;2022-10-02 18:09:00:100\n"  // no fix: NaN
      "0;0;9.8;45.1;5.2;300;8;2022-10-02 18:09:00:200\n"   // fix 1
      "0;0;9.8;45.1;5.2;300;8;2022-10-02 18:09:00:300\n"
      "0;0;9.8;45.1;5.2;300;8;2022-10-02 18:09:00:400\n"
      "0;0;9.8;45.1;5.2;300;5;2022-10-02 18:09:00:500\n"   // fix 2: accuracy changed
      "0;0;9.8;;;;;2022-10-02 18:09:00:600\n"              // gap: no fix
      "0;0;9.8;45.1;5.2;300;5;2022-10-02 18:09:00:700\n"   // same as fix 2 again: no new fix
      "0;0;9.8;45.2;5.3;301;0;2022-10-02 18:09:00:800\n"   // fix 3, no accuracy
      "0;0;9.8;45.2;5.3;301;0;2022-10-02 18:09:00:900\n";
  const AndroSensorData data = readText(header + rows);
  EXPECT_EQ(data.sensors.samples.size(), 10u);
  const auto& fixes = data.locations.fixes;
  ASSERT_EQ(fixes.size(), 3u);
  const std::int64_t t0 = kT0Ms - 359;
  EXPECT_EQ(unixMs(fixes[0].time), t0 + 200);
  EXPECT_EQ(unixMs(fixes[1].time), t0 + 500);
  EXPECT_EQ(unixMs(fixes[2].time), t0 + 800);
  EXPECT_EQ(fixes[0].lat_deg, 45.1);
  EXPECT_EQ(fixes[0].lon_deg, 5.2);
  EXPECT_EQ(fixes[0].h_ellipsoid_m, 300.0);
  EXPECT_EQ(fixes[0].horizontal_accuracy_m, 8.0);
  EXPECT_EQ(fixes[1].horizontal_accuracy_m, 5.0);
  EXPECT_EQ(fixes[2].lat_deg, 45.2);
  EXPECT_EQ(fixes[2].h_ellipsoid_m, 301.0);
  EXPECT_TRUE(std::isnan(fixes[2].horizontal_accuracy_m));
  EXPECT_EQ(fixes[2].satellites, -1);  // no satellites column
  EXPECT_EQ(data.locations.tally.records, 3u);
}

TEST(AndroSensor, NotAndroSensorInputIsRejected) {
  const std::vector<std::string> inputs = {
      "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\n",
      "time,ax,ay,az\n0,1,2,3\n",
      "foo;bar;baz\n1;2;3\n",
      "",
  };
  for (const std::string& text : inputs) {
    const InputError e = inputErrorOf(text);
    EXPECT_EQ(e.line(), 1u) << text;
    EXPECT_EQ(e.file(), kFile);
    EXPECT_EQ(e.message().rfind("not an AndroSensor CSV: ", 0), 0u) << e.message();
  }
}

TEST(AndroSensor, ClockSetDuringRecordingIsNoted) {
  const std::string header =
      "ACCELEROMETER X (m/s²);ACCELEROMETER Y (m/s²);ACCELEROMETER Z (m/s²);"
      "Time since start in ms ;YYYY-MO-DD HH-MI-SS_SSS\n";
  const AndroSensorData steady = readText(header +
                                          "1;2;3;0;2022-10-02 18:09:00:359\n"
                                          "1;2;3;50;2022-10-02 18:09:00:409\n");
  EXPECT_TRUE(steady.sensors.tally.notes.empty());
  const AndroSensorData jumped = readText(header +
                                          "1;2;3;0;2022-10-02 18:09:00:359\n"
                                          "1;2;3;50;2022-10-02 18:09:00:409\n"
                                          "1;2;3;100;2022-10-02 18:09:05:459\n"
                                          "1;2;3;150;2022-10-02 18:09:05:509\n");
  EXPECT_EQ(jumped.sensors.samples.size(), 4u);
  ASSERT_EQ(jumped.sensors.tally.notes.size(), 1u);
  EXPECT_NE(jumped.sensors.tally.notes[0].find(":4: wall clock differs"), std::string::npos)
      << jumped.sensors.tally.notes[0];
}

TEST(AndroSensor, ReadsAFileAndRejectsAMissingOne) {
  const trenchtrace::testing::TempDir dir;
  const std::string path = dir.write("androsensor.csv", kFullHeader + kFullRows);
  const AndroSensorData data = readAndroSensorFile(path);
  EXPECT_EQ(data.sensors.samples.size(), 3u);
  EXPECT_EQ(data.sensors.tally.file, path);
  EXPECT_THROW(readAndroSensorFile(dir.file("no_such.csv")), InputError);
}
