#include "io/survey_file.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/errors.hpp"
#include "core/known_point_accuracy.hpp"
#include "io/profiles.hpp"
#include "io/recording.hpp"

namespace trenchtrace::io {
namespace {
using nlohmann::json;
namespace fs = std::filesystem;

struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw InputError(file, 0, field, message);
  }

  void onlyKeys(const json& object, const std::string& where, std::initializer_list<const char*> allowed) const {
    const std::set<std::string> ok(allowed.begin(), allowed.end());
    for (const auto& [key, value] : object.items()) {
      if (!ok.count(key)) {
        std::string list;
        for (const auto& k : ok) list += (list.empty() ? "" : ", ") + k;
        fail(where.empty() ? key : where + "." + key, "unknown key (expected one of: " + list + ")");
      }
    }
  }

  const json& object(const json& parent, const std::string& key, const std::string& where) const {
    const std::string path = where.empty() ? key : where + "." + key;
    if (!parent.contains(key)) fail(path, "required object is missing");
    if (!parent[key].is_object()) fail(path, "must be an object");
    return parent[key];
  }

  double number(const json& parent, const std::string& key, const std::string& where) const {
    const std::string path = where.empty() ? key : where + "." + key;
    if (!parent.contains(key)) fail(path, "required number is missing");
    if (!parent[key].is_number()) fail(path, "must be a number, found " + parent[key].dump());
    return parent[key].get<double>();
  }

  double numberOr(const json& parent, const std::string& key, const std::string& where, double fallback) const {
    return parent.contains(key) ? number(parent, key, where) : fallback;
  }

  std::string text(const json& parent, const std::string& key, const std::string& where) const {
    const std::string path = where.empty() ? key : where + "." + key;
    if (!parent.contains(key)) fail(path, "required string is missing");
    if (!parent[key].is_string()) fail(path, "must be a string, found " + parent[key].dump());
    return parent[key].get<std::string>();
  }

  std::string textOr(const json& parent, const std::string& key, const std::string& where,
                     const std::string& fallback) const {
    return parent.contains(key) ? text(parent, key, where) : fallback;
  }
};

std::size_t lineOfByte(const std::string& text, std::size_t byte) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i)
    if (text[i] == '\n') ++line;
  return line;
}

// "UTC", "Z", "+02:00", "-0430" -> minutes east of UTC.
int parseUtcOffset_min(const std::string& s, const Reader& r) {
  if (s == "UTC" || s == "Z" || s == "+00:00") return 0;
  const bool ok_shape = (s.size() == 6 && s[3] == ':') || s.size() == 5;
  if (!ok_shape || (s[0] != '+' && s[0] != '-'))
    r.fail("time_zone", "expected \"UTC\" or an offset like \"+02:00\", found \"" + s + "\"");
  const std::string hh = s.substr(1, 2), mm = s.substr(s.size() - 2);
  for (char c : hh + mm)
    if (c < '0' || c > '9') r.fail("time_zone", "expected an offset like \"+02:00\", found \"" + s + "\"");
  const int minutes = std::stoi(hh) * 60 + std::stoi(mm);
  if (minutes > 14 * 60) r.fail("time_zone", "offset beyond 14 hours: \"" + s + "\"");
  return s[0] == '-' ? -minutes : minutes;
}

KnownPoint knownPoint(const json& j, const std::string& where, const Reader& r) {
  if (!j.is_object()) r.fail(where, "must be an object {\"E\":..,\"N\":..,\"H\":..}");
  r.onlyKeys(j, where, {"E", "N", "H", "sigma_xy_m", "sigma_H_m"});
  KnownPoint k{r.number(j, "E", where), r.number(j, "N", where), r.number(j, "H", where)};
  for (auto [key, value] : {std::pair{"sigma_xy_m", &k.sigma_xy_m}, std::pair{"sigma_H_m", &k.sigma_H_m}}) {
    *value = r.numberOr(j, key, where, *value);
    if (!plausibleKnownPointSigma(*value)) r.fail(where + "." + key, kKnownPointSigmaRange);
  }
  return k;
}

}  // namespace

Survey parseSurvey(const std::string& content, const std::string& path, const SurveyReadOptions& options) {
  Reader r{path};
  json root;
  try {
    root = json::parse(content);
  } catch (const json::parse_error& e) {
    throw InputError(path, lineOfByte(content, e.byte), "", std::string("not valid JSON: ") + e.what());
  } catch (const json::exception& e) {  // e.g. a number beyond double's range (out_of_range)
    throw InputError(path, 0, "", std::string("not valid JSON: ") + e.what());
  }
  if (!root.is_object()) r.fail("", "the survey file must be a JSON object");
  r.onlyKeys(root, "", {"name", "operator", "calibration", "crs", "vertical_crs", "geoid_grid", "time_zone",
                        "flexible_network", "magnetic_model", "phone_above_point_m", "inputs", "stations", "phone"});
  Survey s;
  s.file = path;
  const fs::path folder = fs::absolute(fs::path(path)).parent_path();
  s.name = r.textOr(root, "name", "", fs::path(path).stem().string());

  const json& op = r.object(root, "operator", "");
  if (op.contains("profile")) {  // height and step model from the operator's profile
    r.onlyKeys(op, "operator", {"profile"});
    applyOperatorProfile(s, loadProfile(profilesDir(options.profiles_dir), ProfileKind::Operator,
                                        r.text(op, "profile", "operator")));
  } else {
    r.onlyKeys(op, "operator", {"height_m", "step_model", "profile"});
    s.operator_height_m = r.number(op, "height_m", "operator");
    if (!(s.operator_height_m > 0.5 && s.operator_height_m < 2.5))
      r.fail("operator.height_m", "an operator height in metres between 0.5 and 2.5 is expected");
    const json& sm = r.object(op, "step_model", "operator");
    r.onlyKeys(sm, "operator.step_model", {"a", "d"});
    s.step_model.a = r.number(sm, "a", "operator.step_model");
    s.step_model.d_m = r.number(sm, "d", "operator.step_model");
  }

  // The heading calibration from the phone's profile, or given in "calibration" (not both).
  bool heading_from_profile = false;
  if (root.contains("phone")) {
    const json& phone = r.object(root, "phone", "");
    r.onlyKeys(phone, "phone", {"profile"});
    const Profile p =
        loadProfile(profilesDir(options.profiles_dir), ProfileKind::Phone, r.text(phone, "profile", "phone"));
    applyPhoneProfile(s, p);
    heading_from_profile = p.calibrations.count("heading") > 0;
  }
  static const json kNone = json::object();
  const json& cal = root.contains("phone") && !root.contains("calibration") ? kNone : r.object(root, "calibration", "");
  r.onlyKeys(cal, "calibration", {"heading_scale", "heading_offset_deg", "sigma_heading_offset_deg",
                                   "sigma_heading_scale", "sigma_step_scale"});
  if (heading_from_profile) {
    for (const char* key : {"heading_scale", "heading_offset_deg"})
      if (cal.contains(key))
        r.fail(std::string("calibration.") + key, "also given by the heading calibration of phone profile \"" +
                                                      s.phone_profile + "\": remove one");
  } else if (root.contains("phone")) {
    s.heading_scale = r.numberOr(cal, "heading_scale", "calibration", s.heading_scale);
    s.heading_offset_deg = r.numberOr(cal, "heading_offset_deg", "calibration", s.heading_offset_deg);
  } else {
    s.heading_scale = r.number(cal, "heading_scale", "calibration");
    s.heading_offset_deg = r.number(cal, "heading_offset_deg", "calibration");
  }
  s.sigma_heading_offset_deg = r.numberOr(cal, "sigma_heading_offset_deg", "calibration", s.sigma_heading_offset_deg);
  s.sigma_heading_scale = r.numberOr(cal, "sigma_heading_scale", "calibration", s.sigma_heading_scale);
  s.sigma_step_scale = r.numberOr(cal, "sigma_step_scale", "calibration", s.sigma_step_scale);
  for (const auto& [key, value] : {std::pair{"sigma_heading_offset_deg", s.sigma_heading_offset_deg},
                                   std::pair{"sigma_heading_scale", s.sigma_heading_scale},
                                   std::pair{"sigma_step_scale", s.sigma_step_scale}})
    if (!(value > 0)) r.fail(std::string("calibration.") + key, "must be a positive 1-sigma");
  if (!(s.heading_scale > 0.8 && s.heading_scale < 1.2))
    r.fail("calibration.heading_scale", "a scale factor near 1 is expected (0.8 to 1.2)");

  s.crs = r.textOr(root, "crs", "", s.crs);
  s.vertical_crs = r.textOr(root, "vertical_crs", "", s.vertical_crs);
  s.geoid_grid = r.textOr(root, "geoid_grid", "", s.geoid_grid);
  s.wall_clock_utc_offset_min = parseUtcOffset_min(r.textOr(root, "time_zone", "", "UTC"), r);
  if (root.contains("flexible_network")) {
    if (!root["flexible_network"].is_boolean()) r.fail("flexible_network", "must be true or false");
    s.flexible_network = root["flexible_network"].get<bool>();
  }
  s.phone_above_point_m = r.numberOr(root, "phone_above_point_m", "", 0.0);
  if (root.contains("magnetic_model"))
    s.magnetic_model = (folder / r.text(root, "magnetic_model", "")).lexically_normal().string();

  if (!root.contains("inputs") || !root["inputs"].is_array() || root["inputs"].empty())
    r.fail("inputs", "a non-empty list of {\"path\", \"format\"?} is required");
  for (std::size_t i = 0; i < root["inputs"].size(); ++i) {
    const std::string where = "inputs[" + std::to_string(i) + "]";
    const json& in = root["inputs"][i];
    if (!in.is_object()) r.fail(where, "must be an object {\"path\", \"format\"}");
    r.onlyKeys(in, where, {"path", "format"});
    InputFile f;
    f.path = (folder / r.text(in, "path", where)).lexically_normal().string();
    // Optional: without it (or "auto") readRecording tells the format from the content.
    f.format = r.textOr(in, "format", where, "auto");
    try {
      parseFormatName(f.format, path);
    } catch (const InputError&) {
      r.fail(where + ".format", "unknown format \"" + f.format + "\" (supported: " + supportedFormatNames() + ")");
    }
    s.inputs.push_back(std::move(f));
  }

  if (!root.contains("stations") || !root["stations"].is_array() || root["stations"].empty())
    r.fail("stations", "the ordered list of the walk's stops is required");
  std::map<std::string, KnownPoint> known_by_id;
  for (std::size_t i = 0; i < root["stations"].size(); ++i) {
    const std::string where = "stations[" + std::to_string(i) + "]";
    const json& st = root["stations"][i];
    if (!st.is_object()) r.fail(where, "must be an object {\"id\": ...}");
    r.onlyKeys(st, where, {"id", "known", "phone_above_point_m"});
    Station station;
    station.id = r.text(st, "id", where);
    if (station.id.empty()) r.fail(where + ".id", "must not be empty");
    if (st.contains("phone_above_point_m")) station.phone_above_point_m = r.number(st, "phone_above_point_m", where);
    if (st.contains("known")) {
      const KnownPoint k = knownPoint(st["known"], where + ".known", r);
      const auto it = known_by_id.find(station.id);
      if (it != known_by_id.end() && (it->second.E_m != k.E_m || it->second.N_m != k.N_m || it->second.H_m != k.H_m))
        r.fail(where + ".known", "station \"" + station.id + "\" was given other coordinates before");
      known_by_id[station.id] = k;
    }
    s.stations.push_back(std::move(station));
  }
  // A known point given once is known at every visit.
  for (Station& st : s.stations) {
    const auto it = known_by_id.find(st.id);
    if (it != known_by_id.end()) st.known = it->second;
  }
  if (known_by_id.empty())
    r.fail("stations", "at least one station needs \"known\" coordinates (the method needs a known point)");
  return s;
}

Survey readSurveyFile(const std::string& path, const SurveyReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the survey file");
  std::ostringstream buf;
  buf << in.rdbuf();
  return parseSurvey(buf.str(), path, options);
}

}  // namespace trenchtrace::io
