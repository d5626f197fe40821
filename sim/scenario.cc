#include "sim/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "io/errors.h"
#include "io/yaml_check.h"
#include "models/angle.h"
#include "sim/trajectory.h"

namespace azt {
namespace {

// yaml-cpp marks are 0-based; InputError lines are 1-based (0: whole file).
int LineOf(const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

// The scenario's shorthands over the common checks (io/yaml_check.h):
// `what` names the mapping ("imu", "" for the top level), values are
// named what.key.
class Parser : public YamlCheck {
 public:
  explicit Parser(std::string file) : YamlCheck(std::move(file)) {}

  static std::string Where(const std::string& what) {
    return what.empty() ? "the scenario" : what;
  }

  double RequiredNumber(const YAML::Node& map, const std::string& key,
                        const std::string& what) const {
    return Number(Required(map, key, Where(what)), YamlPath(what, key));
  }

  double OptionalNumber(const YAML::Node& map, const std::string& key,
                        double fallback, const std::string& what) const {
    const YAML::Node n = map[key];
    if (!n || n.IsNull()) return fallback;
    return Number(n, YamlPath(what, key));
  }

  double NonNegative(const YAML::Node& map, const std::string& key,
                     double fallback, const std::string& what) const {
    const YAML::Node n = map[key];
    if (!n || n.IsNull()) return fallback;
    return NumberIn(n, YamlPath(what, key), Range::AtLeast(0));
  }

  bool OptionalBool(const YAML::Node& map, const std::string& key,
                    bool fallback, const std::string& what) const {
    const YAML::Node n = map[key];
    if (!n || n.IsNull()) return fallback;
    return Bool(n, YamlPath(what, key));
  }

  int Integer(const YAML::Node& node, const std::string& what) const {
    return YamlCheck::Integer(node, what, -1000000000, 1000000000);
  }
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
  p.RequireMap(node, "imu");
  p.CheckKeys(node, "imu",
              {"arw_deg_per_h_per_sqrt_hz", "bias_instability_deg_per_h",
               "bias_correlation_time_s", "bias_offset_deg_per_h",
               "accel_noise_mg_per_sqrt_hz", "accel_bias_mg", "gyro_scale_ppm",
               "gyro_misalignment_mrad", "vibration", "errors"});
  ImuErrorModel& m = imu->model;
  p.Required(node, "arw_deg_per_h_per_sqrt_hz", "imu");
  m.arw_deg_per_h_per_sqrt_hz =
      p.NonNegative(node, "arw_deg_per_h_per_sqrt_hz", 0.0, "imu");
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
    p.RequireMap(v, "imu.vibration");
    p.CheckKeys(
        v, "imu.vibration",
        {"gyro_deg_per_h_per_sqrt_hz", "accel_mg_per_sqrt_hz", "band_hz"});
    VibrationModel& vib = imu->vibration;
    vib.gyro_deg_per_h_per_sqrt_hz =
        p.NonNegative(v, "gyro_deg_per_h_per_sqrt_hz", 0.0, "imu.vibration");
    vib.accel_mg_per_sqrt_hz =
        p.NonNegative(v, "accel_mg_per_sqrt_hz", 0.0, "imu.vibration");
    const auto band = p.Interval(p.Required(v, "band_hz", "imu.vibration"),
                                 "imu.vibration.band_hz");
    if (!(band.first >= 0.0))
      p.Fail(v["band_hz"], "imu.vibration.band_hz: f_low >= 0 expected");
    vib.band_low_hz = band.first;
    vib.band_high_hz = band.second;
  }
  if (const YAML::Node e = node["errors"]) {
    p.RequireMap(e, "imu.errors");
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

// trajectory.settle: {amplitude_deg: X or [min, max], time_constant_s,
// random_sign}.
void ParseSettle(const Parser& p, const YAML::Node& st, Scenario* s) {
  const std::string what = "trajectory.settle";
  p.RequireMap(st, what);
  p.CheckKeys(st, what, {"amplitude_deg", "time_constant_s", "random_sign"});
  const YAML::Node a = p.Required(st, "amplitude_deg", what);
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
  const double tau =
      p.NumberIn(p.Required(st, "time_constant_s", what),
                 what + ".time_constant_s", Range::Above(0, "s"));
  s->settle.enabled = true;
  s->settle.amplitude_min_rad = DegToRad(lo);
  s->settle.amplitude_max_rad = DegToRad(hi);
  s->settle.time_constant_s = tau;
  if (st["random_sign"]) {
    s->settle.random_sign = p.Bool(st["random_sign"], what + ".random_sign");
  }
}

// One support point, a list of 7 numbers or a map whose missing keys keep
// the previous point's values.
SupportPoint ParseSupportPoint(const Parser& p, const YAML::Node& q,
                               const std::string& what,
                               const SupportPoint& prev) {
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
    sp.enu_m[0] = p.Number(q[1], what + ".east_m");
    sp.enu_m[1] = p.Number(q[2], what + ".north_m");
    sp.enu_m[2] = p.Number(q[3], what + ".up_m");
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
  return sp;
}

void ParseTrajectory(const Parser& p, const YAML::Node& node, Scenario* s) {
  p.RequireMap(node, "trajectory");
  p.CheckKeys(node, "trajectory", {"smoothing_window_s", "points", "settle"});
  s->smoothing_window_s =
      p.NonNegative(node, "smoothing_window_s", 1.0, "trajectory");
  if (const YAML::Node st = node["settle"]) ParseSettle(p, st, s);
  const YAML::Node pts = node["points"];
  if (!pts || !pts.IsSequence() || pts.size() < 2) {
    p.Fail(pts ? pts : node,
           "trajectory.points: a list of at least two support points expected");
  }
  SupportPoint prev;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const YAML::Node q = pts[i];
    const std::string what = "trajectory.points[" + std::to_string(i) + "]";
    const SupportPoint sp = ParseSupportPoint(p, q, what, prev);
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
    p.RequireMap(node, what);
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
    if (node["spacing_s"]) {
      spacing_s = p.NumberIn(node["spacing_s"], what + ".spacing_s",
                             Range::Above(0, "s"));
    }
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
  p.CheckUniqueKeys(node, "stations");
  bool any_known_given = false;
  for (const auto& kv : node) {
    const std::string name = kv.first.Scalar();
    if (!ValidStationName(name)) {
      p.Fail(kv.first, "stations: name '" + name +
                           "' must be letters, digits, '_', '-' or '.'");
    }
    const std::string what = "stations." + name;
    p.RequireMap(kv.second, what);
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
      p.Required(q, "interval", what);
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
    rule->count = p.YamlCheck::Integer(node, "sets", 1, 99);
    return;
  }
  p.RequireMap(node, "sets");
  p.CheckKeys(node, "sets",
              {"count", "switch_on", "time_origin_s", "time_step_s"});
  if (node["count"])
    rule->count = p.YamlCheck::Integer(node["count"], "sets.count", 1, 99);
  if (const YAML::Node so = node["switch_on"]) {
    rule->new_switch_on_per_set =
        p.Choice(so, "sets.switch_on", {"each_set", "once"}) == "each_set";
  }
  rule->time_origin_s = p.OptionalNumber(node, "time_origin_s", 0.0, "sets");
  rule->time_step_s = p.NonNegative(node, "time_step_s", 0.0, "sets");
}

// The {set: N, station: NAME, reading: K} of a gross error or a mislabel:
// a set of the scenario, a station with readings, one of its readings
// (after static_periods and sets).
struct ReadingRef {
  int set = 0;
  std::string station;
  int reading = 0;
};
ReadingRef ReadReadingRef(const Parser& p, const YAML::Node& q,
                          const std::string& what, const Scenario& s) {
  ReadingRef r;
  r.set = p.YamlCheck::Integer(p.Required(q, "set", what), what + ".set", 1,
                               s.sets.count);
  r.station = p.String(p.Required(q, "station", what), what + ".station");
  int readings = 0;
  for (const ScenarioStaticPeriod& sp : s.static_periods) {
    if (sp.station == r.station) {
      readings += static_cast<int>(sp.readings.size());
    }
  }
  if (readings == 0) {
    p.Fail(q["station"], what + ".station: '" + r.station +
                             "' is not a station with readings");
  }
  r.reading = p.Integer(p.Required(q, "reading", what), what + ".reading");
  if (r.reading < 1 || r.reading > readings) {
    p.Fail(q["reading"], what + ".reading: a reading from 1 to " +
                             std::to_string(readings) + " of station " +
                             r.station + " expected");
  }
  return r;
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
    p.RequireMap(q, what);
    p.CheckKeys(q, what, {"set", "station", "reading", "hz_mgon"});
    ScenarioGrossError g;
    g.line = LineOf(q);
    const ReadingRef ref = ReadReadingRef(p, q, what, *s);
    g.set = ref.set;
    g.station = ref.station;
    g.reading = ref.reading;
    const double mgon =
        p.NumberIn(p.Required(q, "hz_mgon", what), what + ".hz_mgon",
                   Range{-1.0e6, 1.0e6, true, true, "mgon"});
    g.hz_rad = MgonToRad(mgon);
    s->gross_errors.push_back(g);
  }
}

// mistakes: {gyro_units: ..., accel_units: ..., gyro_axis_flip: x|y|z,
// tps_degrees: bool, face_two_unreduced: bool, mislabel: [{set, station,
// reading, as}]} (after stations, static_periods and sets).
void ParseMistakes(const Parser& p, const YAML::Node& node, Scenario* s) {
  p.RequireMap(node, "mistakes");
  p.CheckKeys(node, "mistakes",
              {"gyro_units", "accel_units", "gyro_axis_flip", "tps_degrees",
               "face_two_unreduced", "mislabel"});
  ScenarioMistakes& m = s->mistakes;
  if (node["gyro_units"]) {
    m.gyro_units =
        p.Choice(node["gyro_units"], "mistakes.gyro_units",
                 {"rad_s_as_deg_s", "deg_s_as_rad_s", "delta_as_rate"});
  }
  if (node["accel_units"]) {
    m.accel_units =
        p.Choice(node["accel_units"], "mistakes.accel_units", {"m_s2_as_g"});
  }
  if (node["gyro_axis_flip"]) {
    m.gyro_axis_flip = p.Choice(node["gyro_axis_flip"],
                                "mistakes.gyro_axis_flip", {"x", "y", "z"})[0] -
                       'x';
  }
  m.tps_degrees = p.OptionalBool(node, "tps_degrees", false, "mistakes");
  m.face_two_unreduced =
      p.OptionalBool(node, "face_two_unreduced", false, "mistakes");
  if (const YAML::Node list = node["mislabel"]) {
    if (!list.IsSequence()) {
      p.Fail(list,
             "mistakes.mislabel: a list of {set: N, station: NAME, "
             "reading: K, as: NAME} expected");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node q = list[i];
      const std::string what = "mistakes.mislabel[" + std::to_string(i) + "]";
      p.RequireMap(q, what);
      p.CheckKeys(q, what, {"set", "station", "reading", "as"});
      ScenarioMislabel g;
      g.line = LineOf(q);
      const ReadingRef ref = ReadReadingRef(p, q, what, *s);
      g.set = ref.set;
      g.station = ref.station;
      g.reading = ref.reading;
      g.as = p.String(p.Required(q, "as", what), what + ".as");
      if (s->StationIndex(g.as) < 0 || g.as == g.station) {
        p.Fail(q["as"], what + ".as: another station of the scenario expected");
      }
      m.mislabel.push_back(g);
    }
  }
}

// name, seed, rate_hz.
void ParseHeader(const Parser& p, const YAML::Node& root, Scenario* s) {
  s->name = p.String(p.Required(root, "name", "the scenario"), "name");
  if (const YAML::Node seed = root["seed"]) {
    const double v = p.Number(seed, "seed");
    if (!(v >= 0 && v == std::floor(v) && v < 9.0e15)) {
      p.Fail(seed,
             "seed: a non-negative integer expected, got " + seed.Scalar());
    }
    s->seed = static_cast<std::uint64_t>(v);
  }
  s->rate_hz = p.NumberIn(p.Required(root, "rate_hz", "the scenario"),
                          "rate_hz", Range{0.0, 10000.0, true, false, "Hz"});
}

// site: {latitude_deg, longitude_deg, height_m}, all required.
void ParseSite(const Parser& p, const YAML::Node& root, Scenario* s) {
  const YAML::Node site = p.Required(root, "site", "the scenario");
  p.RequireMap(site, "site");
  p.CheckKeys(site, "site", {"latitude_deg", "longitude_deg", "height_m"});
  const double lat_deg =
      p.NumberIn(p.Required(site, "latitude_deg", "site"), "site.latitude_deg",
                 Range{-89.0, 89.0, true, true, ""});
  s->site.latitude_rad = DegToRad(lat_deg);
  s->site.longitude_rad =
      DegToRad(p.RequiredNumber(site, "longitude_deg", "site"));
  s->site.height_m = p.RequiredNumber(site, "height_m", "site");
}

// tps: {ac_sigma_mgon, zenith_gon} and imu_to_gap1: {offset_gon, ...}.
void ParseTpsAndImuToGap1(const Parser& p, const YAML::Node& root,
                          Scenario* s) {
  s->ac_sigma_rad = MgonToRad(0.5);
  s->zenith_rad = GonToRad(100.0);
  if (const YAML::Node tps = root["tps"]) {
    p.RequireMap(tps, "tps");
    p.CheckKeys(tps, "tps", {"ac_sigma_mgon", "zenith_gon"});
    s->ac_sigma_rad =
        MgonToRad(p.NonNegative(tps, "ac_sigma_mgon", 0.5, "tps"));
    if (tps["zenith_gon"]) {
      s->zenith_rad =
          GonToRad(p.NumberIn(tps["zenith_gon"], "tps.zenith_gon",
                              Range{50.0, 150.0, true, true, "gon (face I)"}));
    }
  }
  s->delta_rad = GonToRad(100.0);
  if (const YAML::Node g = root["imu_to_gap1"]) {
    p.RequireMap(g, "imu_to_gap1");
    p.CheckKeys(
        g, "imu_to_gap1",
        {"offset_gon", "tilt_mgon", "estimate_offset", "estimate_tilt"});
    s->delta_rad =
        GonToRad(p.OptionalNumber(g, "offset_gon", 100.0, "imu_to_gap1"));
    s->epsilon_rad =
        MgonToRad(p.OptionalNumber(g, "tilt_mgon", 0.0, "imu_to_gap1"));
    s->estimate_delta =
        p.OptionalBool(g, "estimate_offset", false, "imu_to_gap1");
    s->estimate_epsilon =
        p.OptionalBool(g, "estimate_tilt", false, "imu_to_gap1");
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
  const Parser p(file_name);
  const YAML::Node loaded = LoadYamlText(yaml_text, file_name);
  const YAML::Node& root = loaded;
  if (!root.IsMap()) {
    throw InputError(file_name, 0,
                     "a scenario mapping (name:, site:, ...) expected");
  }
  p.CheckKeys(root, "the scenario",
              {"name", "seed", "rate_hz", "site", "imu", "trajectory",
               "stations", "tps", "imu_to_gap1", "static_periods", "sets",
               "gross_errors", "mistakes"});
  Scenario s;
  s.source_file = file_name;
  ParseHeader(p, root, &s);
  ParseSite(p, root, &s);
  const YAML::Node imu = p.Required(root, "imu", "the scenario");
  ParseImu(p, imu, &s.imu);
  if (s.imu.vibration.enabled() &&
      s.imu.vibration.band_low_hz >= 0.5 * s.rate_hz) {
    p.Fail(imu["vibration"],
           "imu.vibration.band_hz: f_low below the Nyquist frequency expected");
  }
  const YAML::Node trajectory = p.Required(root, "trajectory", "the scenario");
  ParseTrajectory(p, trajectory, &s);
  if (s.smoothing_window_s > 0.0 && s.smoothing_window_s < 2.0 / s.rate_hz) {
    p.Fail(trajectory["smoothing_window_s"],
           "trajectory.smoothing_window_s: 0 or at least two sample intervals "
           "expected");
  }
  ParseStations(p, p.Required(root, "stations", "the scenario"), &s);
  ParseTpsAndImuToGap1(p, root, &s);
  const Trajectory traj(s);
  ParseStaticPeriods(p, p.Required(root, "static_periods", "the scenario"),
                     traj, &s);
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
