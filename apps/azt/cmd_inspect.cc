// azt inspect FILE [--json F]: what a file is and what it holds (docs/commands.md,
// JSON keys docs/results.md).
#include <gflags/gflags.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "apps/azt/command.h"
#include "apps/azt/common_flags.h"
#include "estimator/motion_detection.h"
#include "io/atomic_file.h"
#include "io/campaign.h"
#include "io/errors.h"
#include "io/file_kind.h"
#include "io/imu_log.h"
#include "io/kvh_binary.h"
#include "io/kvh_csv.h"
#include "io/leica_gsi.h"
#include "io/tps_text.h"
#include "models/angle.h"
#include "models/imu_noise.h"

DEFINE_double(rate_hz, 0.0,
              "Nominal data rate of an IMU log in Hz (overrides a CSV "
              "preamble; the only time base of binary format A)");
DEFINE_string(rotation_format, "rate",
              "Gyro fields of a binary log: rate (rad/s) or delta (rad per "
              "sample)");

namespace azt {
namespace cli {
namespace {

std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "unknown";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string BaseName(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  const size_t dot = name.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

// The numbers `inspect` tells about an IMU log beyond the reader's own.
struct ImuLogFigures {
  size_t n = 0;
  Eigen::Vector3d mean_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_f = Eigen::Vector3d::Zero();
  bool timed = false;
  double t0 = NAN, t1 = NAN, duration = NAN, rate = NAN;
  bool detected = false;  // static periods detected (needs a time base)
  std::vector<StaticPeriod> static_periods;
};

ImuLogFigures ComputeFigures(const ImuLog& log) {
  ImuLogFigures fig;
  const size_t n = log.samples.size();
  fig.n = n;
  Eigen::Vector3d& mean_w = fig.mean_w;
  Eigen::Vector3d& mean_f = fig.mean_f;
  for (const ImuSample& s : log.samples) {
    mean_w += s.omega_ib_c_rad_s;
    mean_f += s.f_ib_c_m_s2;
  }
  if (n > 0) {
    mean_w /= static_cast<double>(n);
    mean_f /= static_cast<double>(n);
  }
  fig.timed = n > 0 && std::isfinite(log.samples.front().time_s);
  fig.t0 = fig.timed ? log.samples.front().time_s : NAN;
  fig.t1 = fig.timed ? log.samples.back().time_s : NAN;
  fig.duration = fig.timed ? log.duration_s() : NAN;
  fig.rate = log.measured_rate_hz > 0.0 ? log.measured_rate_hz : NAN;
  // Static periods by the motion detection of 'azt process' (paper 2.3.1),
  // with its default thresholds; a log without time base has none.
  fig.detected = fig.timed && std::isfinite(fig.rate) && n > 0;
  if (fig.detected) {
    fig.static_periods =
        DetectStaticPeriods(log.samples, fig.rate, MotionDetectionOptions());
  }
  return fig;
}

void PrintImuLog(const ImuLog& log, const ImuLogFigures& fig,
                 std::ostream& out) {
  const size_t n = fig.n;
  const Eigen::Vector3d& mean_w = fig.mean_w;
  const Eigen::Vector3d& mean_f = fig.mean_f;
  const bool timed = fig.timed;
  const double t0 = fig.t0, t1 = fig.t1, duration = fig.duration,
               rate = fig.rate;
  const bool detected = fig.detected;
  const std::vector<StaticPeriod>& static_periods = fig.static_periods;
  out << "kind:             " << ImuLogKindName(log.kind) << "\n"
      << "samples:          " << n << "\n"
      << "rate:             " << Fixed(rate, 3) << " Hz measured, "
      << (log.nominal_rate_hz > 0.0 ? Fixed(log.nominal_rate_hz, 3) + " Hz"
                                    : std::string("unknown"))
      << " nominal\n"
      << "duration:         " << Fixed(duration, 3)
      << " s (t = " << Fixed(t0, 6) << " .. " << Fixed(t1, 6) << " s"
      << (UtcTimeText(t0).empty()
              ? std::string()
              : " = " + UtcTimeText(t0) + " .. " + UtcTimeText(t1))
      << ")\n"
      << "sequence gaps:    " << log.sequence_gaps << " ("
      << log.missing_samples << " missing samples)\n";
  for (size_t k = 0; k < log.gaps.size() && k < 5; ++k) {
    out << "                  " << log.gaps[k].count
        << " missing after t = " << Fixed(log.gaps[k].time_s, 6) << " s\n";
  }
  if (log.gaps.size() > 5) out << "                  ...\n";
  if (log.kind != ImuLogKind::kKvhCsv) {
    out << "CRC errors:       " << log.crc_errors << "\n";
    if (log.skipped_bytes > 0) {
      out << "skipped bytes:    " << log.skipped_bytes
          << " (outside messages)\n";
    }
    if (log.truncated_tail_bytes > 0) {
      out << "truncated end:    " << log.truncated_tail_bytes
          << " bytes of an incomplete last message\n";
    }
  }
  out << "bad status:       " << log.bad_status_samples << " samples";
  if (!log.bad_status_times_s.empty()) {
    out << " (first at t =";
    for (double t : log.bad_status_times_s) out << " " << Fixed(t, 3);
    out << " s)";
  }
  out << "\n"
      << "mean rate:        x " << Fixed(RadPerSToDegPerH(mean_w.x()), 3)
      << "  y " << Fixed(RadPerSToDegPerH(mean_w.y()), 3) << "  z "
      << Fixed(RadPerSToDegPerH(mean_w.z()), 3) << " deg/h\n"
      << "mean spec. force: x " << Fixed(mean_f.x() / kStandardGravityMPerS2, 6)
      << "  y " << Fixed(mean_f.y() / kStandardGravityMPerS2, 6) << "  z "
      << Fixed(mean_f.z() / kStandardGravityMPerS2, 6) << " g\n";
  if (log.has_temperature) {
    out << "temperature:      " << Fixed(log.temperature_min_c, 1) << " .. "
        << Fixed(log.temperature_max_c, 1) << " C\n";
  }
  out << "static periods:   ";
  if (!detected) {
    out << "not detected (no time base)\n";
  } else {
    out << static_periods.size() << "\n";
    for (const StaticPeriod& p : static_periods) {
      out << "                  " << Fixed(p.t0_s, 3) << " .. " << Fixed(p.t1_s, 3)
          << " s (" << Fixed(p.t1_s - p.t0_s, 1) << " s)\n";
    }
  }
  if (!log.rate_warning.empty()) out << "warning:          " << log.rate_warning << "\n";
  if (!log.truncation_warning.empty()) {
    out << "warning:          " << log.truncation_warning << "\n";
  }
  if (!timed && n > 0) {
    out << "note:             format A has no time stamps; --rate_hz gives the "
           "time base\n";
  }

}

void ImuLogJson(const ImuLog& log, const ImuLogFigures& fig,
                nlohmann::json* json) {
  const size_t n = fig.n;
  const Eigen::Vector3d& mean_w = fig.mean_w;
  const Eigen::Vector3d& mean_f = fig.mean_f;
  const double t0 = fig.t0, t1 = fig.t1, duration = fig.duration,
               rate = fig.rate;
  nlohmann::json& j = *json;
  j["kind"] = "imu";
  j["format"] = log.kind == ImuLogKind::kKvhCsv       ? "kvh_csv"
                : log.kind == ImuLogKind::kKvhBinaryA ? "kvh_binary_a"
                                                      : "kvh_binary_b";
  j["samples"] = n;
  j["rate_hz"] = NumberOrNull(rate);
  j["nominal_rate_hz"] = log.nominal_rate_hz > 0.0
                             ? nlohmann::json(log.nominal_rate_hz)
                             : nlohmann::json(nullptr);
  j["rate_warning"] = log.rate_warning;
  j["truncation_warning"] = log.truncation_warning;
  j["duration_s"] = NumberOrNull(duration);
  j["t0_s"] = NumberOrNull(t0);
  j["t1_s"] = NumberOrNull(t1);
  j["sequence_gaps"] = log.sequence_gaps;
  j["missing_samples"] = log.missing_samples;
  nlohmann::json gaps = nlohmann::json::array();
  for (const SequenceGap& g : log.gaps) {
    gaps.push_back({{"time_s", NumberOrNull(g.time_s)}, {"count", g.count}});
  }
  j["gaps"] = gaps;
  j["crc_errors"] = log.crc_errors;
  j["skipped_bytes"] = log.skipped_bytes;
  j["truncated_tail_bytes"] = log.truncated_tail_bytes;
  j["bad_status_samples"] = log.bad_status_samples;
  j["mean_rate_deg_per_h"] = {RadPerSToDegPerH(mean_w.x()),
                              RadPerSToDegPerH(mean_w.y()),
                              RadPerSToDegPerH(mean_w.z())};
  j["mean_specific_force_g"] = {mean_f.x() / kStandardGravityMPerS2,
                                mean_f.y() / kStandardGravityMPerS2,
                                mean_f.z() / kStandardGravityMPerS2};
  if (log.has_temperature) {
    j["temperature_c"] = {{"min", log.temperature_min_c},
                          {"max", log.temperature_max_c}};
  }
  nlohmann::json periods = nlohmann::json::array();
  for (const StaticPeriod& p : fig.static_periods) {
    periods.push_back({p.t0_s, p.t1_s});
  }
  j["static_periods"] = periods;
  j["static_periods_detected"] = fig.detected;
}


void InspectImu(const std::string& path, FileKind kind, std::ostream& out,
                nlohmann::json* json) {
  ImuReadOptions options;
  options.nominal_rate_hz = FLAGS_rate_hz;
  options.require_time = false;
  if (FLAGS_rotation_format == "delta") {
    options.rotation_format = RotationFormat::kDelta;
  } else if (FLAGS_rotation_format != "rate") {
    throw UsageError{"--rotation_format must be 'rate' or 'delta', not '" +
                     FLAGS_rotation_format + "'"};
  }
  const ImuLog log = kind == FileKind::kKvhCsv ? ReadKvhCsv(path, options)
                                               : ReadKvhBinary(path, options);
  const ImuLogFigures fig = ComputeFigures(log);
  PrintImuLog(log, fig, out);
  ImuLogJson(log, fig, json);
}

void InspectTps(const std::string& path, FileKind kind, std::ostream& out,
                nlohmann::json* json) {
  std::vector<TpsReading> readings;
  if (kind == FileKind::kTpsText) {
    readings = ReadTpsText(path);
  } else {
    GsiReadOptions options;
    options.station = BaseName(path);  // a GSI file does not name its station
    readings = ReadLeicaGsi(path, options);
  }
  struct PerStation {
    long readings = 0, face1 = 0, face2 = 0;
    double t0 = NAN, t1 = NAN;
  };
  std::vector<std::string> order;
  std::map<std::string, PerStation> stations;
  for (const TpsReading& r : readings) {
    if (!stations.count(r.station)) order.push_back(r.station);
    PerStation& p = stations[r.station];
    ++p.readings;
    ++(r.face == 2 ? p.face2 : p.face1);
    if (std::isfinite(r.time_s)) {
      p.t0 = std::isfinite(p.t0) ? std::min(p.t0, r.time_s) : r.time_s;
      p.t1 = std::isfinite(p.t1) ? std::max(p.t1, r.time_s) : r.time_s;
    }
  }
  out << "kind:             " << FileKindName(kind) << "\n"
      << "readings:         " << readings.size() << "\n"
      << "stations:         " << order.size() << "\n";
  if (kind != FileKind::kTpsText) {
    out << "                  (a GSI file does not name its station; shown "
           "under the file name, the campaign names it)\n";
  }
  nlohmann::json per = nlohmann::json::object();
  for (const std::string& name : order) {
    const PerStation& p = stations[name];
    out << "  " << name << ": " << p.readings << " readings (face I " << p.face1
        << ", face II " << p.face2 << "), t = " << Fixed(p.t0, 2) << " .. "
        << Fixed(p.t1, 2) << " s\n";
    per[name] = {{"readings", p.readings},
                 {"face1", p.face1},
                 {"face2", p.face2},
                 {"t0_s", NumberOrNull(p.t0)},
                 {"t1_s", NumberOrNull(p.t1)}};
  }
  nlohmann::json& j = *json;
  j["kind"] = "tps";
  j["format"] = kind == FileKind::kTpsText ? "text"
                : kind == FileKind::kGsi8  ? "gsi8"
                                           : "gsi16";
  j["readings"] = readings.size();
  j["stations"] = order;
  j["by_station"] = per;
}

// A campaign file: validated completely (LoadCampaign), then summarised.
void InspectCampaign(const std::string& path, std::ostream& out,
                     nlohmann::json* json) {
  const Campaign c = LoadCampaign(path);
  out << "kind:             campaign YAML (valid)\n"
      << "name:             " << c.name << "\n"
      << "method:           " << MethodName(c.processing.method) << "\n"
      << "stations:         " << c.stations.size() << "\n";
  nlohmann::json stations = nlohmann::json::array();
  for (const StationSpec& s : c.stations) {
    out << "  " << s.name << ": "
        << (s.orientation_gon
                ? "known, orientation " + Fixed(*s.orientation_gon, 5) +
                      " gon, sigma " + Fixed(s.sigma_mgon, 3) + " mgon"
                : std::string("unknown (estimated)"))
        << "\n";
    stations.push_back(s.name);
  }
  out << "sets:             " << c.sets.size() << "\n";
  nlohmann::json sets = nlohmann::json::array();
  for (const SetSpec& s : c.sets) {
    if (s.excluded) {
      out << "  " << s.name << ": excluded by the campaign\n";
      sets.push_back({{"name", s.name}, {"excluded", true}});
      continue;
    }
    size_t readings = 0;
    for (const TpsFileSpec& f : s.tps) readings += f.readings.size();
    out << "  " << s.name << ": " << s.imu_path << ", " << s.tps.size()
        << " TPS file(s), " << readings << " readings\n";
    sets.push_back(
        {{"name", s.name}, {"imu", s.imu_path}, {"tps_readings", readings}});
  }
  nlohmann::json& j = *json;
  j["kind"] = "campaign";
  j["name"] = c.name;
  j["stations"] = stations;
  j["sets"] = sets;
}

int RunInspect(const std::vector<std::string>& positional,
               const Context& ctx) {
  if (positional.size() != 1) {
    throw UsageError{"'inspect' takes exactly one FILE"};
  }
  const std::string& path = positional[0];
  const FileKind kind = DetectFileKind(path);
  std::ostringstream out;
  nlohmann::json json;
  out << "file:             " << path << "\n";
  switch (kind) {
    case FileKind::kKvhCsv:
    case FileKind::kKvhBinaryA:
    case FileKind::kKvhBinaryB:
      InspectImu(path, kind, out, &json);
      break;
    case FileKind::kTpsText:
    case FileKind::kGsi8:
    case FileKind::kGsi16:
      InspectTps(path, kind, out, &json);
      break;
    case FileKind::kCampaignYaml:
      InspectCampaign(path, out, &json);
      break;
    default:
      throw InputError(
          path, 0,
          "not a file azt knows (expected a KVH CSV or binary log, "
          "TPS text, Leica GSI or a campaign YAML)");
  }
  json["file"] = path;
  // Everything is read and checked before anything is written.
  if (!FLAGS_json.empty()) WriteFileAtomically(FLAGS_json, json.dump(2) + "\n");
  ctx.out << out.str();
  return kExitOk;
}

}  // namespace

extern const Command kInspectCommand = {
    "inspect",
    "inspect FILE [--json F] [--rate_hz R] [--rotation_format rate|delta]",
    "summary of an IMU log or TPS file",
    "Detects the kind of FILE from its content (KVH 1750 CSV or binary log,\n"
    "TPS readings as text, Leica GSI-8/16) and prints what it holds: for an\n"
    "IMU log samples, nominal and measured rate, duration, sequence gaps,\n"
    "missing samples, CRC errors, bad status, mean rates (deg/h), mean\n"
    "specific force (g) and temperature; for TPS files the readings per\n"
    "station, faces and time span; a campaign file is validated and its\n"
    "stations and sets listed. --json writes the keys of docs/results.md.",
    {"json", "rate_hz", "rotation_format"},
    &RunInspect};

}  // namespace cli
}  // namespace azt
