#include "sim/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "io/errors.h"
#include "models/angle.h"
#include "sim/trajectory.h"

namespace azt {
namespace {

// yaml-cpp marks are 0-based; InputError lines are 1-based (0: whole file).
int LineOf(const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& what) const {
    throw InputError(file_, LineOf(at), what);
  }

  void ExpectMap(const YAML::Node& node, const std::string& what) const {
    if (!node.IsMap()) Fail(node, what + ": a map {key: value, ...} expected");
  }

  // Refuses keys outside `allowed` (catches typos such as 'arw_deg_per_h').
  void CheckKeys(const YAML::Node& map, const std::string& what,
                 const std::set<std::string>& allowed) const {
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>("");
      if (allowed.count(key) == 0) {
        std::string list;
        for (const std::string& a : allowed)
          list += (list.empty() ? "" : ", ") + a;
        Fail(kv.first, "unknown key '" + key + "' in " + what +
                           "; expected one of: " + list);
      }
    }
  }

  double Number(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) Fail(node, what + ": a number expected");
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) Fail(node, what + ": a finite number expected");
      return v;
    } catch (const YAML::Exception&) {
      Fail(node, what + ": a number expected, got '" + node.Scalar() + "'");
    }
  }

  // "site" + "height_m" -> "site.height_m"; top level: just the key.
  static std::string Join(const std::string& what, const std::string& key) {
    return what.empty() ? key : what + "." + key;
  }

  double RequiredNumber(const YAML::Node& map, const std::string& key,
                        const std::string& what) const {
    const YAML::Node n = map[key];
    if (!n) Fail(map, Join(what, key) + ": a number is required");
    return Number(n, Join(what, key));
  }

  double OptionalNumber(const YAML::Node& map, const std::string& key,
                        double fallback, const std::string& what) const {
    const YAML::Node n = map[key];
    if (!n || n.IsNull()) return fallback;
    return Number(n, what + "." + key);
  }

  double NonNegative(const YAML::Node& map, const std::string& key,
                     double fallback, const std::string& what) const {
    const double v = OptionalNumber(map, key, fallback, what);
    if (!(v >= 0.0))
      Fail(map[key], what + "." + key + ": a value >= 0 expected");
    return v;
  }

  bool Bool(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) Fail(node, what + ": true or false expected");
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(node,
           what + ": true or false expected, got '" + node.Scalar() + "'");
    }
  }

  bool OptionalBool(const YAML::Node& map, const std::string& key,
                    bool fallback, const std::string& what) const {
    const YAML::Node n = map[key];
    if (!n || n.IsNull()) return fallback;
    return Bool(n, what + "." + key);
  }

  int Integer(const YAML::Node& node, const std::string& what) const {
    const double v = Number(node, what);
    if (v != std::floor(v) || std::fabs(v) > 1e9) {
      Fail(node, what + ": an integer expected");
    }
    return static_cast<int>(v);
  }

  std::string String(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) Fail(node, what + ": a string expected");
    return node.Scalar();
  }

  // [a, b] with a < b.
  std::pair<double, double> Interval(const YAML::Node& node,
                                     const std::string& what) const {
    if (!node.IsSequence() || node.size() != 2) {
      Fail(node, what + ": an interval [t0_s, t1_s] expected");
    }
    const double a = Number(node[0], what + "[0]");
    const double b = Number(node[1], what + "[1]");
    if (!(a < b)) Fail(node, what + ": t0_s < t1_s expected");
    return {a, b};
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

bool ValidStationName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                    (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

void ParseImu(const Parser& p, const YAML::Node& node, ScenarioImu* imu) {
  p.ExpectMap(node, "imu");
  p.CheckKeys(node, "imu",
              {"arw_deg_per_h_per_sqrt_hz", "bias_instability_deg_per_h",
               "bias_correlation_time_s", "bias_offset_deg_per_h",
               "accel_noise_mg_per_sqrt_hz", "accel_bias_mg", "gyro_scale_ppm",
               "gyro_misalignment_mrad", "vibration", "errors"});
  ImuErrorModel& m = imu->model;
  m.arw_deg_per_h_per_sqrt_hz =
      p.NonNegative(node, "arw_deg_per_h_per_sqrt_hz", 0.0, "imu");
  if (!node["arw_deg_per_h_per_sqrt_hz"]) {
    p.Fail(node, "imu: key 'arw_deg_per_h_per_sqrt_hz' (a number) is required");
  }
  m.bias_instability_deg_per_h =
      p.NonNegative(node, "bias_instability_deg_per_h", 0.0, "imu");
  m.bias_correlation_time_s =
      p.NonNegative(node, "bias_correlation_time_s", 0.0, "imu");
  m.bias_offset_deg_per_h =
      p.NonNegative(node, "bias_offset_deg_per_h", 0.0, "imu");
  m.accel_noise_mg_per_sqrt_hz =
      p.NonNegative(node, "accel_noise_mg_per_sqrt_hz", 0.0, "imu");
  m.accel_bias_mg = p.NonNegative(node, "accel_bias_mg", 0.0, "imu");
  m.gyro_scale_ppm = p.NonNegative(node, "gyro_scale_ppm", 0.0, "imu");
  imu->gyro_misalignment_mrad =
      p.NonNegative(node, "gyro_misalignment_mrad", 0.0, "imu");
  if (const YAML::Node v = node["vibration"]) {
    p.ExpectMap(v, "imu.vibration");
    p.CheckKeys(
        v, "imu.vibration",
        {"gyro_deg_per_h_per_sqrt_hz", "accel_mg_per_sqrt_hz", "band_hz"});
    VibrationModel& vib = imu->vibration;
    vib.gyro_deg_per_h_per_sqrt_hz =
        p.NonNegative(v, "gyro_deg_per_h_per_sqrt_hz", 0.0, "imu.vibration");
    vib.accel_mg_per_sqrt_hz =
        p.NonNegative(v, "accel_mg_per_sqrt_hz", 0.0, "imu.vibration");
    if (!v["band_hz"])
      p.Fail(v, "imu.vibration: key 'band_hz' [f_low, f_high] is required");
    const auto band = p.Interval(v["band_hz"], "imu.vibration.band_hz");
    if (!(band.first >= 0.0))
      p.Fail(v["band_hz"], "imu.vibration.band_hz: f_low >= 0 expected");
    vib.band_low_hz = band.first;
    vib.band_high_hz = band.second;
  }
  if (const YAML::Node e = node["errors"]) {
    p.ExpectMap(e, "imu.errors");
    p.CheckKeys(e, "imu.errors",
                {"white", "bias_instability", "bias_offset", "scale",
                 "misalignment", "vibration", "accel_noise", "accel_bias"});
    ImuErrorSwitches& s = imu->errors;
    s.white = p.OptionalBool(e, "white", true, "imu.errors");
    s.bias_instability =
        p.OptionalBool(e, "bias_instability", true, "imu.errors");
    s.bias_offset = p.OptionalBool(e, "bias_offset", true, "imu.errors");
    s.scale = p.OptionalBool(e, "scale", true, "imu.errors");
    s.misalignment = p.OptionalBool(e, "misalignment", true, "imu.errors");
    s.vibration = p.OptionalBool(e, "vibration", true, "imu.errors");
    s.accel_noise = p.OptionalBool(e, "accel_noise", true, "imu.errors");
    s.accel_bias = p.OptionalBool(e, "accel_bias", true, "imu.errors");
  }
}

void ParseTrajectory(const Parser& p, const YAML::Node& node, Scenario* s) {
  p.ExpectMap(node, "trajectory");
  p.CheckKeys(node, "trajectory", {"smoothing_window_s", "points", "settle"});
  s->smoothing_window_s =
      p.NonNegative(node, "smoothing_window_s", 1.0, "trajectory");
  if (const YAML::Node st = node["settle"]) {
    const std::string what = "trajectory.settle";
    p.ExpectMap(st, what);
    p.CheckKeys(st, what, {"amplitude_deg", "time_constant_s", "random_sign"});
    const YAML::Node a = st["amplitude_deg"];
    if (!a) p.Fail(st, what + ".amplitude_deg: a number or [min, max] is required");
    double lo = 0.0, hi = 0.0;
    if (a.IsSequence()) {
      if (a.size() != 2) p.Fail(a, what + ".amplitude_deg: [min, max] expected");
      lo = p.Number(a[0], what + ".amplitude_deg[0]");
      hi = p.Number(a[1], what + ".amplitude_deg[1]");
    } else {
      lo = hi = p.Number(a, what + ".amplitude_deg");
    }
    if (!(lo >= 0.0 && hi >= lo && hi <= 90.0)) {
      p.Fail(a, what + ".amplitude_deg: 0 <= min <= max <= 90 expected");
    }
    const double tau = p.RequiredNumber(st, "time_constant_s", what);
    if (!(tau > 0.0)) {
      p.Fail(st["time_constant_s"], what + ".time_constant_s: > 0 expected");
    }
    s->settle.enabled = true;
    s->settle.amplitude_min_rad = DegToRad(lo);
    s->settle.amplitude_max_rad = DegToRad(hi);
    s->settle.time_constant_s = tau;
    if (st["random_sign"]) {
      s->settle.random_sign = p.Bool(st["random_sign"], what + ".random_sign");
    }
  }
  const YAML::Node pts = node["points"];
  if (!pts || !pts.IsSequence() || pts.size() < 2) {
    p.Fail(pts ? pts : node,
           "trajectory.points: a list of at least two support points expected");
  }
  SupportPoint prev;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const YAML::Node q = pts[i];
    const std::string what = "trajectory.points[" + std::to_string(i) + "]";
    SupportPoint sp = prev;
    sp.line = LineOf(q);
    double roll_deg = RadToDeg(prev.attitude.roll_rad);
    double pitch_deg = RadToDeg(prev.attitude.pitch_rad);
    double yaw_deg = RadToDeg(prev.attitude.yaw_rad);
    if (q.IsSequence()) {
      if (q.size() != 7) {
        p.Fail(q, what +
                      ": [t_s, east_m, north_m, up_m, roll_deg, pitch_deg, "
                      "yaw_deg] (7 numbers) expected");
      }
      sp.t_s = p.Number(q[0], what + ".t_s");
      for (int k = 0; k < 3; ++k) sp.enu_m[k] = p.Number(q[k + 1], what);
      roll_deg = p.Number(q[4], what + ".roll_deg");
      pitch_deg = p.Number(q[5], what + ".pitch_deg");
      yaw_deg = p.Number(q[6], what + ".yaw_deg");
    } else if (q.IsMap()) {
      p.CheckKeys(q, what,
                  {"t_s", "east_m", "north_m", "up_m", "roll_deg", "pitch_deg",
                   "yaw_deg"});
      sp.t_s = p.RequiredNumber(q, "t_s", what);
      sp.enu_m[0] = p.OptionalNumber(q, "east_m", sp.enu_m[0], what);
      sp.enu_m[1] = p.OptionalNumber(q, "north_m", sp.enu_m[1], what);
      sp.enu_m[2] = p.OptionalNumber(q, "up_m", sp.enu_m[2], what);
      roll_deg = p.OptionalNumber(q, "roll_deg", roll_deg, what);
      pitch_deg = p.OptionalNumber(q, "pitch_deg", pitch_deg, what);
      yaw_deg = p.OptionalNumber(q, "yaw_deg", yaw_deg, what);
    } else {
      p.Fail(q, what + ": a list of 7 numbers or a map {t_s: ...} expected");
    }
    if (!(std::fabs(pitch_deg) < 80.0)) {
      p.Fail(q, what + ": |pitch_deg| < 80 expected (eq. 1 is singular at 90)");
    }
    sp.attitude.roll_rad = DegToRad(roll_deg);
    sp.attitude.pitch_rad = DegToRad(pitch_deg);
    sp.attitude.yaw_rad = DegToRad(yaw_deg);  // not wrapped: turns accumulate
    if (i > 0 && !(sp.t_s > prev.t_s)) {
      p.Fail(q, what + ": t_s greater than the previous point's " +
                    std::to_string(prev.t_s) + " expected");
    }
    if (i == 0 && sp.t_s != 0.0) {
      p.Fail(q, what + ": the first support point must be at t_s = 0");
    }
    s->points.push_back(sp);
    prev = sp;
  }
}

std::vector<PlannedReading> ParseReadings(const Parser& p,
                                          const YAML::Node& node,
                                          const std::string& what, double t0,
                                          double t1) {
  int count = 4;
  std::vector<int> faces = {1, 2};
  double spacing_s = 5.0;
  bool has_start = false;
  double start_s = 0.0;
  std::vector<double> times;
  if (node) {
    p.ExpectMap(node, what);
    p.CheckKeys(node, what,
                {"count", "faces", "spacing_s", "start_s", "times_s"});
    if (node["count"]) count = p.Integer(node["count"], what + ".count");
    if (const YAML::Node f = node["faces"]) {
      if (!f.IsSequence() || f.size() == 0) {
        p.Fail(f, what + ".faces: a non-empty list of 1 and 2 expected");
      }
      faces.clear();
      for (const YAML::Node& x : f) {
        const int face = p.Integer(x, what + ".faces");
        if (face != 1 && face != 2) p.Fail(x, what + ".faces: 1 or 2 expected");
        faces.push_back(face);
      }
    }
    spacing_s = p.OptionalNumber(node, "spacing_s", spacing_s, what);
    if (!(spacing_s > 0.0))
      p.Fail(node["spacing_s"], what + ".spacing_s: > 0 expected");
    if (node["start_s"]) {
      has_start = true;
      start_s = p.Number(node["start_s"], what + ".start_s");
    }
    if (const YAML::Node ts = node["times_s"]) {
      if (!ts.IsSequence() || ts.size() == 0) {
        p.Fail(ts, what + ".times_s: a non-empty list of times expected");
      }
      for (const YAML::Node& x : ts)
        times.push_back(p.Number(x, what + ".times_s"));
      if (node["count"] && count != static_cast<int>(times.size())) {
        p.Fail(node["count"],
               what + ".count: equal to the number of times_s expected");
      }
      if (node["spacing_s"] || has_start) {
        p.Fail(ts, what + ": times_s or spacing_s/start_s, not both");
      }
    }
  }
  if (times.empty()) {
    if (count < 1)
      p.Fail(node ? node : YAML::Node(), what + ".count: >= 1 expected");
    const double span = spacing_s * (count - 1);
    const double first =
        has_start ? t0 + start_s : 0.5 * (t0 + t1) - 0.5 * span;
    for (int k = 0; k < count; ++k) times.push_back(first + k * spacing_s);
  }
  std::vector<PlannedReading> out;
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!(times[k] >= t0 && times[k] <= t1)) {
      p.Fail(node, what + ": reading time " + std::to_string(times[k]) +
                       " s outside its static period [" + std::to_string(t0) +
                       ", " + std::to_string(t1) + "]");
    }
    out.push_back({times[k], faces[k % faces.size()]});
  }
  return out;
}

void ParseStations(const Parser& p, const YAML::Node& node, Scenario* s) {
  if (!node.IsMap() || node.size() == 0) {
    p.Fail(
        node,
        "stations: a map of station name -> {orientation_gon: ...} expected");
  }
  bool any_known_given = false;
  for (const auto& kv : node) {
    const std::string name = kv.first.as<std::string>("");
    if (!ValidStationName(name)) {
      p.Fail(kv.first, "stations: name '" + name +
                           "' must be letters, digits, '_', '-' or '.'");
    }
    const std::string what = "stations." + name;
    p.ExpectMap(kv.second, what);
    p.CheckKeys(kv.second, what, {"orientation_gon", "known", "sigma_mgon"});
    ScenarioStation st;
    st.name = name;
    st.orientation_rad =
        GonToRad(p.RequiredNumber(kv.second, "orientation_gon", what));
    if (kv.second["known"]) {
      any_known_given = true;
      st.known = p.Bool(kv.second["known"], what + ".known");
    }
    st.sigma_mgon = p.NonNegative(kv.second, "sigma_mgon", 0.0, what);
    s->stations.push_back(st);
  }
  // Default: the first station is the known datum, the others unknown.
  if (!any_known_given) s->stations.front().known = true;
}

void ParseStaticPeriods(const Parser& p, const YAML::Node& node,
                        const Trajectory& traj, Scenario* s) {
  if (!node.IsSequence() || node.size() == 0) {
    p.Fail(node,
           "static_periods: a non-empty list of [t0_s, t1_s] or "
           "{interval: [t0_s, t1_s], station: NAME} expected");
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node q = node[i];
    const std::string what = "static_periods[" + std::to_string(i) + "]";
    ScenarioStaticPeriod sp;
    sp.line = LineOf(q);
    if (q.IsMap()) {
      p.CheckKeys(q, what, {"interval", "station", "readings"});
      if (!q["interval"])
        p.Fail(q, what + ": key 'interval' [t0_s, t1_s] is required");
    }
    // Construct, never assign: yaml-cpp's Node::operator= writes through.
    const YAML::Node interval = q.IsMap() ? q["interval"] : q;
    const auto iv = p.Interval(interval, what + ".interval");
    sp.t0_s = iv.first;
    sp.t1_s = iv.second;
    if (sp.t0_s < 0.0 || sp.t1_s > s->points.back().t_s) {
      p.Fail(interval, what + ": interval inside the trajectory [0, " +
                           std::to_string(s->points.back().t_s) +
                           "] s expected");
    }
    if (!s->static_periods.empty() &&
        !(sp.t0_s > s->static_periods.back().t1_s)) {
      p.Fail(interval,
             what + ": periods in time order, not overlapping, expected");
    }
    double moving_at_s = 0.0;
    if (!traj.IsAtRest(sp.t0_s, sp.t1_s, &moving_at_s)) {
      p.Fail(interval, what + ": the smoothed trajectory moves at t = " +
                           std::to_string(moving_at_s) +
                           " s; a static period must lie where the platform "
                           "is at rest (mind the smoothing window of " +
                           std::to_string(s->smoothing_window_s) + " s)");
    }
    if (q.IsMap() && q["station"]) {
      sp.station = p.String(q["station"], what + ".station");
      if (s->StationIndex(sp.station) < 0) {
        p.Fail(q["station"], what + ".station: '" + sp.station +
                                 "' is not listed under stations");
      }
      sp.readings =
          ParseReadings(p, q["readings"], what + ".readings", sp.t0_s, sp.t1_s);
    } else if (q.IsMap() && q["readings"]) {
      p.Fail(q["readings"], what + ": readings need a 'station'");
    }
    s->static_periods.push_back(sp);
  }
}

void ParseSets(const Parser& p, const YAML::Node& node, SetRule* rule) {
  if (node.IsScalar()) {
    rule->count = p.Integer(node, "sets");
  } else {
    p.ExpectMap(node, "sets");
    p.CheckKeys(node, "sets",
                {"count", "switch_on", "time_origin_s", "time_step_s"});
    if (node["count"]) rule->count = p.Integer(node["count"], "sets.count");
    if (const YAML::Node so = node["switch_on"]) {
      const std::string v = p.String(so, "sets.switch_on");
      if (v == "each_set") {
        rule->new_switch_on_per_set = true;
      } else if (v == "once") {
        rule->new_switch_on_per_set = false;
      } else {
        p.Fail(so, "sets.switch_on: 'each_set' or 'once' expected");
      }
    }
    rule->time_origin_s = p.OptionalNumber(node, "time_origin_s", 0.0, "sets");
    rule->time_step_s = p.NonNegative(node, "time_step_s", 0.0, "sets");
  }
  if (rule->count < 1 || rule->count > 99) {
    p.Fail(node, "sets: a count from 1 to 99 expected");
  }
}

// gross_errors: [{set: 4, station: BOTTOM, reading: 2, hz_mgon: 15}, ...]
// (after static_periods and sets: the station must have readings, the
// reading index must exist in every set).
void ParseGrossErrors(const Parser& p, const YAML::Node& node, Scenario* s) {
  if (!node.IsSequence()) {
    p.Fail(node,
           "gross_errors: a list of {set: N, station: NAME, reading: K, "
           "hz_mgon: X} expected");
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node q = node[i];
    const std::string what = "gross_errors[" + std::to_string(i) + "]";
    p.ExpectMap(q, what);
    p.CheckKeys(q, what, {"set", "station", "reading", "hz_mgon"});
    for (const char* key : {"set", "station", "reading", "hz_mgon"}) {
      if (!q[key]) p.Fail(q, what + ": key '" + key + "' is required");
    }
    ScenarioGrossError g;
    g.line = LineOf(q);
    g.set = p.Integer(q["set"], what + ".set");
    if (g.set < 1 || g.set > s->sets.count) {
      p.Fail(q["set"], what + ".set: a set from 1 to " +
                           std::to_string(s->sets.count) + " expected");
    }
    g.station = p.String(q["station"], what + ".station");
    int readings = 0;
    for (const ScenarioStaticPeriod& sp : s->static_periods) {
      if (sp.station == g.station) {
        readings += static_cast<int>(sp.readings.size());
      }
    }
    if (readings == 0) {
      p.Fail(q["station"], what + ".station: '" + g.station +
                               "' is not a station with readings");
    }
    g.reading = p.Integer(q["reading"], what + ".reading");
    if (g.reading < 1 || g.reading > readings) {
      p.Fail(q["reading"], what + ".reading: a reading from 1 to " +
                               std::to_string(readings) + " of station " +
                               g.station + " expected");
    }
    const double mgon = p.Number(q["hz_mgon"], what + ".hz_mgon");
    if (!(std::fabs(mgon) < 1.0e6)) {
      p.Fail(q["hz_mgon"], what + ".hz_mgon: |error| < 1e6 mgon expected");
    }
    g.hz_rad = MgonToRad(mgon);
    s->gross_errors.push_back(g);
  }
}

// mistakes: {gyro_units: ..., accel_units: ..., gyro_axis_flip: x|y|z,
// tps_degrees: bool, face_two_unreduced: bool, mislabel: [{set, station,
// reading, as}]} (after stations, static_periods and sets).
void ParseMistakes(const Parser& p, const YAML::Node& node, Scenario* s) {
  p.ExpectMap(node, "mistakes");
  p.CheckKeys(node, "mistakes",
              {"gyro_units", "accel_units", "gyro_axis_flip", "tps_degrees",
               "face_two_unreduced", "mislabel"});
  ScenarioMistakes& m = s->mistakes;
  if (node["gyro_units"]) {
    m.gyro_units = p.String(node["gyro_units"], "mistakes.gyro_units");
    if (m.gyro_units != "rad_s_as_deg_s" && m.gyro_units != "deg_s_as_rad_s" &&
        m.gyro_units != "delta_as_rate") {
      p.Fail(node["gyro_units"],
             "mistakes.gyro_units: rad_s_as_deg_s, deg_s_as_rad_s or "
             "delta_as_rate expected");
    }
  }
  if (node["accel_units"]) {
    m.accel_units = p.String(node["accel_units"], "mistakes.accel_units");
    if (m.accel_units != "m_s2_as_g") {
      p.Fail(node["accel_units"], "mistakes.accel_units: m_s2_as_g expected");
    }
  }
  if (node["gyro_axis_flip"]) {
    const std::string a =
        p.String(node["gyro_axis_flip"], "mistakes.gyro_axis_flip");
    if (a != "x" && a != "y" && a != "z") {
      p.Fail(node["gyro_axis_flip"],
             "mistakes.gyro_axis_flip: x, y or z expected");
    }
    m.gyro_axis_flip = a[0] - 'x';
  }
  m.tps_degrees = p.OptionalBool(node, "tps_degrees", false, "mistakes");
  m.face_two_unreduced =
      p.OptionalBool(node, "face_two_unreduced", false, "mistakes");
  if (const YAML::Node list = node["mislabel"]) {
    if (!list.IsSequence()) {
      p.Fail(list, "mistakes.mislabel: a list of {set: N, station: NAME, "
                   "reading: K, as: NAME} expected");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node q = list[i];
      const std::string what = "mistakes.mislabel[" + std::to_string(i) + "]";
      p.ExpectMap(q, what);
      p.CheckKeys(q, what, {"set", "station", "reading", "as"});
      for (const char* key : {"set", "station", "reading", "as"}) {
        if (!q[key]) p.Fail(q, what + ": key '" + key + "' is required");
      }
      ScenarioMislabel g;
      g.line = LineOf(q);
      g.set = p.Integer(q["set"], what + ".set");
      if (g.set < 1 || g.set > s->sets.count) {
        p.Fail(q["set"], what + ".set: a set from 1 to " +
                             std::to_string(s->sets.count) + " expected");
      }
      g.station = p.String(q["station"], what + ".station");
      int readings = 0;
      for (const ScenarioStaticPeriod& sp : s->static_periods) {
        if (sp.station == g.station) {
          readings += static_cast<int>(sp.readings.size());
        }
      }
      if (readings == 0) {
        p.Fail(q["station"], what + ".station: '" + g.station +
                                 "' is not a station with readings");
      }
      g.reading = p.Integer(q["reading"], what + ".reading");
      if (g.reading < 1 || g.reading > readings) {
        p.Fail(q["reading"], what + ".reading: a reading from 1 to " +
                                 std::to_string(readings) + " of station " +
                                 g.station + " expected");
      }
      g.as = p.String(q["as"], what + ".as");
      if (s->StationIndex(g.as) < 0 || g.as == g.station) {
        p.Fail(q["as"],
               what + ".as: another station of the scenario expected");
      }
      m.mislabel.push_back(g);
    }
  }
}

}  // namespace

int Scenario::StationIndex(const std::string& station_name) const {
  for (std::size_t i = 0; i < stations.size(); ++i) {
    if (stations[i].name == station_name) return static_cast<int>(i);
  }
  return -1;
}

Scenario ParseScenario(const std::string& yaml_text,
                       const std::string& file_name) {
  Parser p(file_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(file_name, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                     "not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) {
    throw InputError(file_name, 0,
                     "a scenario map (name:, site:, ...) expected");
  }
  p.CheckKeys(root, "the scenario",
              {"name", "seed", "rate_hz", "site", "imu", "trajectory",
               "stations", "tps", "imu_to_gap1", "static_periods", "sets",
               "gross_errors", "mistakes"});
  Scenario s;
  s.source_file = file_name;
  if (!root["name"]) p.Fail(root, "key 'name' is required");
  s.name = p.String(root["name"], "name");
  if (const YAML::Node seed = root["seed"]) {
    const double v = p.Number(seed, "seed");
    if (!(v >= 0 && v == std::floor(v) && v < 9.0e15)) {
      p.Fail(seed, "seed: a non-negative integer expected");
    }
    s.seed = static_cast<std::uint64_t>(v);
  }
  s.rate_hz = p.RequiredNumber(root, "rate_hz", "");
  if (!(s.rate_hz > 0.0 && s.rate_hz <= 10000.0)) {
    p.Fail(root["rate_hz"], "rate_hz: a rate in (0, 10000] Hz expected");
  }
  const YAML::Node site = root["site"];
  if (!site)
    p.Fail(root,
           "key 'site' {latitude_deg, longitude_deg, height_m} is required");
  p.ExpectMap(site, "site");
  p.CheckKeys(site, "site", {"latitude_deg", "longitude_deg", "height_m"});
  const double lat_deg = p.RequiredNumber(site, "latitude_deg", "site");
  if (!(std::fabs(lat_deg) < 89.0))
    p.Fail(site["latitude_deg"], "site.latitude_deg: |latitude| < 89 expected");
  s.site.latitude_rad = DegToRad(lat_deg);
  s.site.longitude_rad =
      DegToRad(p.RequiredNumber(site, "longitude_deg", "site"));
  s.site.height_m = p.RequiredNumber(site, "height_m", "site");

  if (!root["imu"]) p.Fail(root, "key 'imu' (the IMU error model) is required");
  ParseImu(p, root["imu"], &s.imu);
  if (s.imu.vibration.enabled() &&
      s.imu.vibration.band_low_hz >= 0.5 * s.rate_hz) {
    p.Fail(root["imu"]["vibration"],
           "imu.vibration.band_hz: f_low below the Nyquist frequency expected");
  }

  if (!root["trajectory"]) p.Fail(root, "key 'trajectory' is required");
  ParseTrajectory(p, root["trajectory"], &s);
  if (s.smoothing_window_s > 0.0 && s.smoothing_window_s < 2.0 / s.rate_hz) {
    p.Fail(root["trajectory"]["smoothing_window_s"],
           "trajectory.smoothing_window_s: 0 or at least two sample intervals "
           "expected");
  }

  if (!root["stations"]) p.Fail(root, "key 'stations' is required");
  ParseStations(p, root["stations"], &s);

  s.ac_sigma_rad = MgonToRad(0.5);
  s.zenith_rad = GonToRad(100.0);
  if (const YAML::Node tps = root["tps"]) {
    p.ExpectMap(tps, "tps");
    p.CheckKeys(tps, "tps", {"ac_sigma_mgon", "zenith_gon"});
    s.ac_sigma_rad = MgonToRad(p.NonNegative(tps, "ac_sigma_mgon", 0.5, "tps"));
    const double v_gon = p.OptionalNumber(tps, "zenith_gon", 100.0, "tps");
    if (!(v_gon > 50.0 && v_gon < 150.0)) {
      p.Fail(tps["zenith_gon"],
             "tps.zenith_gon: a face-I zenith angle in (50, 150) gon expected");
    }
    s.zenith_rad = GonToRad(v_gon);
  }
  s.delta_rad = GonToRad(100.0);
  if (const YAML::Node g = root["imu_to_gap1"]) {
    p.ExpectMap(g, "imu_to_gap1");
    p.CheckKeys(
        g, "imu_to_gap1",
        {"offset_gon", "tilt_mgon", "estimate_offset", "estimate_tilt"});
    s.delta_rad =
        GonToRad(p.OptionalNumber(g, "offset_gon", 100.0, "imu_to_gap1"));
    s.epsilon_rad =
        MgonToRad(p.OptionalNumber(g, "tilt_mgon", 0.0, "imu_to_gap1"));
    s.estimate_delta =
        p.OptionalBool(g, "estimate_offset", false, "imu_to_gap1");
    s.estimate_epsilon =
        p.OptionalBool(g, "estimate_tilt", false, "imu_to_gap1");
  }

  const Trajectory traj(s);
  if (!root["static_periods"]) p.Fail(root, "key 'static_periods' is required");
  ParseStaticPeriods(p, root["static_periods"], traj, &s);

  if (const YAML::Node sets = root["sets"]) ParseSets(p, sets, &s.sets);
  if (const YAML::Node g = root["gross_errors"]) ParseGrossErrors(p, g, &s);
  if (const YAML::Node m = root["mistakes"]) ParseMistakes(p, m, &s);
  return s;
}

Scenario LoadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the scenario file");
  std::stringstream text;
  text << in.rdbuf();
  return ParseScenario(text.str(), path);
}

}  // namespace azt
