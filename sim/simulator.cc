#include "sim/simulator.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <system_error>

#include "io/atomic_file.h"
#include "io/errors.h"
#include "io/log_writer.h"
#include "io/parallel.h"
#include "io/text_format.h"
#include "models/ac_observation.h"
#include "models/angle.h"
#include "models/imu_noise.h"
#include "sim/trajectory.h"

namespace azt {
namespace {

// Seed-sequence word that separates the TPS noise from the IMU streams.
constexpr std::uint32_t kTpsStreamKind = 1;
// ... and the draw of a random gross error from both.
constexpr std::uint32_t kGrossErrorStreamKind = 2;
constexpr std::uint32_t kSettleStreamKind = 3;
// Temperature written into the simulated log (no thermal model).
constexpr float kSimulatedTemperatureC = 30.0f;
constexpr long kProgressEverySamples = 8192;

// 12 significant digits: exact for values given in the scenario with up to
// 12 digits (gon, mgon, deg/h), far below any noise.
double Round12(double x) {
  return std::stod(StrPrintf("%.12g", x)) + 0.0;
}  // no -0

std::string SetName(int index) { return StrPrintf("set%02d", index + 1); }

nlohmann::json Vec(const Eigen::Vector3d& v, double scale) {
  return nlohmann::json::array(
      {Round12(v[0] * scale), Round12(v[1] * scale), Round12(v[2] * scale)});
}

// Stations that some static period reads from, in scenario order.
std::vector<const ScenarioStation*> ObservedStations(const Scenario& s) {
  std::vector<const ScenarioStation*> out;
  for (const ScenarioStation& st : s.stations) {
    for (const ScenarioStaticPeriod& p : s.static_periods) {
      if (p.station == st.name && !p.readings.empty()) {
        out.push_back(&st);
        break;
      }
    }
  }
  return out;
}

// Where the platform rests at each observed station (local east-north-up
// from the site, the smoothed trajectory at the middle of each of its
// periods with readings). The campaign gives one position per station, so a
// station read at two places is refused. Stations at the site are left out
// (the campaign's default), and the whole map is empty unless some station
// is horizontally away from the site: a purely vertical offset (a shaft)
// changes neither the earth rate nor the transport rate, so such campaigns
// stay fixed-site ones, as before.
std::map<std::string, Eigen::Vector3d> StationPositions(const Scenario& s,
                                                        const Trajectory& traj) {
  // Two rests of one station closer than this are the same place (the
  // smoothed trajectory is exactly constant at rest).
  constexpr double kSamePlaceM = 1e-3;
  std::map<std::string, Eigen::Vector3d> out;
  bool away = false;
  for (const ScenarioStaticPeriod& p : s.static_periods) {
    if (p.readings.empty() || p.station.empty()) continue;
    const Eigen::Vector3d enu =
        traj.Smoothed(0.5 * (p.t0_s + p.t1_s)).head<3>();
    const auto it = out.find(p.station);
    if (it == out.end()) {
      out[p.station] = enu;
    } else if ((it->second - enu).norm() > kSamePlaceM) {
      throw InputError(s.source_file, p.line,
                       "station " + p.station +
                           " is read at two different places; the campaign "
                           "gives one position per station (use another "
                           "station name for the second place)");
    }
    away |= enu.head<2>().norm() > kSamePlaceM;
  }
  for (auto it = out.begin(); it != out.end();) {
    it = it->second.isZero(0.0) ? out.erase(it) : std::next(it);
  }
  if (!away) out.clear();
  return out;
}

std::string CampaignYaml(const Scenario& s, const SimulationResult& r,
                         const std::map<std::string, Eigen::Vector3d>& enu) {
  const ImuErrorModel& m = s.imu.model;
  std::string y;
  y += "# Written by azt simulate from " +
       YamlQuoted(std::filesystem::path(s.source_file).filename().string()) +
       ", seed " + std::to_string(r.seed) + ". Truth: truth.json.\n";
  y += "name: " + YamlQuoted(s.name) + "\n";
  y += "site: {latitude_deg: " +
       StrPrintf("%.12g", RadToDeg(s.site.latitude_rad)) + ", longitude_deg: " +
       StrPrintf("%.12g", RadToDeg(s.site.longitude_rad)) +
       ", height_m: " + StrPrintf("%.12g", s.site.height_m) + "}\n";
  y += "imu:\n";
  y += "  arw_deg_per_h_per_sqrt_hz: " +
       StrPrintf("%.12g", m.arw_deg_per_h_per_sqrt_hz) + "\n";
  y += "  bias_instability_deg_per_h: " +
       StrPrintf("%.12g", m.bias_instability_deg_per_h) + "\n";
  if (m.bias_correlation_time_s > 0.0) {
    y += "  bias_correlation_time_s: " +
         StrPrintf("%.12g", m.bias_correlation_time_s) + "\n";
  }
  if (m.bias_offset_deg_per_h > 0.0) {
    y += "  bias_offset_deg_per_h: " +
         StrPrintf("%.12g", m.bias_offset_deg_per_h) + "\n";
  }
  if (m.accel_noise_mg_per_sqrt_hz > 0.0) {
    y += "  accel_noise_mg_per_sqrt_hz: " +
         StrPrintf("%.12g", m.accel_noise_mg_per_sqrt_hz) + "\n";
  }
  if (m.accel_bias_mg > 0.0)
    y += "  accel_bias_mg: " + StrPrintf("%.12g", m.accel_bias_mg) + "\n";
  y += "  rate_hz: " + StrPrintf("%.12g", s.rate_hz) + "\n";
  y += "tps: {ac_sigma_mgon: " + StrPrintf("%.12g", RadToMgon(s.ac_sigma_rad)) +
       "}\n";
  y += "imu_to_gap1_offset_gon: " +
       (s.estimate_delta ? std::string("estimate")
                         : StrPrintf("%.12g", RadToGon(s.delta_rad))) +
       "\n";
  y += "imu_to_gap1_tilt_mgon: " +
       (s.estimate_epsilon ? std::string("estimate")
                           : StrPrintf("%.12g", RadToMgon(s.epsilon_rad))) +
       "\n";
  y += "stations:\n";
  for (const ScenarioStation* st : ObservedStations(s)) {
    y += "  " + st->name + ": {";
    std::string sep;
    if (st->known) {
      y += "orientation_gon: " +
           StrPrintf("%.12g", WrapGon0To400(RadToGon(st->orientation_rad))) +
           ", sigma_mgon: " + StrPrintf("%.12g", st->sigma_mgon);
      sep = ", ";
    }
    const auto it = enu.find(st->name);
    if (it != enu.end()) {
      y += sep + "position: {east_m: " + StrPrintf("%.12g", it->second.x()) +
           ", north_m: " + StrPrintf("%.12g", it->second.y()) +
           ", up_m: " + StrPrintf("%.12g", it->second.z()) + "}";
    }
    y += "}\n";
  }
  y += "sets:\n";
  for (const SimulatedSet& set : r.sets) {
    y += "  - {name: " + set.name + ", imu: " + set.imu_file +
         ", tps: " + set.tps_file + "}\n";
  }
  y += "processing:\n  method: batch\n  static_intervals: auto\n";
  return y;
}

std::string TruthJson(const Scenario& s, const SimulationResult& r) {
  using nlohmann::json;
  json j;
  j["scenario"] = s.name;
  j["seed"] = r.seed;
  j["rate_hz"] = s.rate_hz;
  json stations = json::object();
  for (const ScenarioStation& st : s.stations) {
    stations[st.name] = {{"orientation_gon",
                          Round12(WrapGon0To400(RadToGon(st.orientation_rad)))},
                         {"known", st.known}};
  }
  j["stations"] = stations;
  j["imu_to_gap1_offset_gon"] = Round12(RadToGon(s.delta_rad));
  j["imu_to_gap1_tilt_mgon"] = Round12(RadToMgon(s.epsilon_rad));
  const ImuErrorSwitches& e = s.imu.errors;
  j["errors"] = {{"white", e.white},
                 {"bias_instability", e.bias_instability},
                 {"bias_offset", e.bias_offset},
                 {"scale", e.scale},
                 {"misalignment", e.misalignment},
                 {"vibration", e.vibration},
                 {"accel_noise", e.accel_noise},
                 {"accel_bias", e.accel_bias}};
  j["bias_model"] = s.imu.model.bias_instability_deg_per_h <= 0.0 ? "none"
                    : s.imu.model.bias_correlation_time_s > 0.0 ? "gauss_markov"
                                                                : "flicker";
  if (!r.sets.empty()) {
    const DrawnImuErrors& d = r.sets.front().drawn;
    j["gyro_scale_ppm"] = Vec(d.gyro_scale, 1e6);
    json mis = json::array();
    for (int k = 0; k < 3; ++k) {
      mis.push_back(Vec(d.gyro_misalignment_rad.row(k).transpose(), 1e3));
    }
    j["gyro_misalignment_mrad"] = mis;
  }
  json sets = json::array();
  for (const SimulatedSet& set : r.sets) {
    json intervals = json::array();
    for (const auto& iv : set.static_intervals_s) {
      intervals.push_back({Round12(iv.first), Round12(iv.second)});
    }
    sets.push_back(
        {{"name", set.name},
         {"imu", set.imu_file},
         {"tps", set.tps_file},
         {"samples", set.num_samples},
         {"readings", set.readings.size()},
         {"time_origin_s", set.time_origin_s},
         {"static_intervals", intervals},
         {"bias_offset_deg_per_h",
          Vec(set.drawn.gyro_bias_offset_rad_s, RadPerSToDegPerH(1.0))},
         {"gyro_scale_ppm", Vec(set.drawn.gyro_scale, 1e6)},
         {"accel_bias_mg",
          Vec(set.drawn.accel_bias_m_s2, 1e3 / kStandardGravityMPerS2)}});
  }
  j["sets"] = sets;
  json transfers = json::array();
  for (const TrueTransfer& t : r.transfers) {
    transfers.push_back({{"set", t.set},
                         {"from", t.from},
                         {"to", t.to},
                         {"from_period", t.from_period},
                         {"to_period", t.to_period},
                         {"orientation_offset_gon",
                          Round12(RadToGon(t.orientation_offset_rad))}});
  }
  j["transfers"] = transfers;
  json gross = json::array();
  for (const InjectedGrossError& g : r.gross_errors) {
    gross.push_back({{"set", g.set},
                     {"set_name", g.set_name},
                     {"station", g.station},
                     {"reading", g.reading},
                     {"time_s", Round12(g.time_s)},
                     {"hz_mgon", Round12(RadToMgon(g.hz_rad))}});
  }
  j["gross_errors"] = gross;
  return j.dump(2) + "\n";
}

}  // namespace

// Set `set`'s trajectory: the scenario's, with its settles drawn
// (trajectory.settle: amplitude uniform in [min, max], sign +-1 with equal
// chance when random_sign) at the start of every static period but the
// first.
Trajectory SetTrajectory(const Scenario& s, std::uint64_t seed, int set) {
  Trajectory traj(s);
  if (!s.settle.enabled) return traj;
  NormalRng rng(seed, kSettleStreamKind, static_cast<std::uint32_t>(set) + 1,
                0, 0);
  std::vector<SettleEvent> events;
  for (std::size_t p = 1; p < s.static_periods.size(); ++p) {
    SettleEvent e;
    e.t0_s = s.static_periods[p].t0_s;
    e.time_constant_s = s.settle.time_constant_s;
    e.amplitude_rad = s.settle.amplitude_min_rad +
                      rng.Uniform() * (s.settle.amplitude_max_rad -
                                       s.settle.amplitude_min_rad);
    if (s.settle.random_sign && rng.Uniform() < 0.5) {
      e.amplitude_rad = -e.amplitude_rad;
    }
    events.push_back(e);
  }
  traj.SetSettles(std::move(events));
  return traj;
}

namespace {

// What one set adds to the result.
struct SetOutput {
  SimulatedSet set;
  std::vector<TrueTransfer> transfers;
  std::vector<InjectedGrossError> gross_errors;
};

// The progress callback fed from the threads of the sets, one at a time.
struct SetProgress {
  SetProgress(const std::function<void(double)>& callback_in, long total_in)
      : callback(callback_in), total(total_in) {}
  const std::function<void(double)>& callback;
  long total = 0;
  std::mutex mutex;
  long done = 0;
  void Add(long samples) {
    std::lock_guard<std::mutex> lock(mutex);
    done += samples;
    callback(static_cast<double>(done) / static_cast<double>(total));
  }
};

// The IMU samples of set i along its trajectory, with the IMU errors
// drawn for the set: kept in set->samples when asked, and written to the
// CSV log when writing files (returned uncommitted: the caller commits it
// when the whole set succeeded; null without files).
std::unique_ptr<KvhCsvWriter> SimulateImuSamples(const Scenario& s, const SimulationOptions& options,
                        std::uint64_t seed, int i, std::size_t n,
                        const Trajectory& traj, const std::string& imu_path,
                        SetProgress* progress, SimulatedSet* set) {
  ImuErrorGenerator errors(s.imu, s.rate_hz, seed, i,
                           s.sets.new_switch_on_per_set);
  set->drawn = errors.drawn();
  std::unique_ptr<KvhCsvWriter> writer;
  if (options.write_files) {
    writer = std::make_unique<KvhCsvWriter>(imu_path, s.rate_hz);
  }
  if (options.keep_samples) set->samples.reserve(n);
  ImuSample sample;
  sample.temperature_c = kSimulatedTemperatureC;
  sample.status = kKvhStatusValid;
  TrajectorySampler sampler(traj);  // traj.At, bit for bit, faster
  for (std::size_t k = 0; k < n; ++k) {
    const double t_s = traj.SampleTime(k);
    const TrajectoryState x = sampler.At(t_s);
    const bool moving =
        !x.v_n_m_s.isZero(0.0) || !x.euler_rate_rad_s.isZero(0.0);
    errors.Apply(x.omega_ib_c_rad_s, x.f_ib_c_m_s2, moving,
                 &sample.omega_ib_c_rad_s, &sample.f_ib_c_m_s2);
    sample.time_s = t_s + set->time_origin_s;
    sample.sequence = static_cast<std::int16_t>(k % 128);
    if (writer) writer->Write(sample);
    if (options.keep_samples) set->samples.push_back(sample);
    if (options.progress && ((k + 1) % kProgressEverySamples) == 0) {
      progress->Add(kProgressEverySamples);
    }
  }
  set->num_samples = static_cast<long>(n);
  return writer;
}

// Autocollimation readings at the true attitude (docs/conventions.md)
// plus N(0, sigma_AC) noise and the scenario's gross errors of this set
// (recorded in out->gross_errors); returns the periods read, in order.
std::vector<int> SimulateReadings(const Scenario& s, std::uint64_t seed, int i,
                                  const Trajectory& traj,
                                  const std::vector<ScenarioGrossError>& gross,
                                  SetOutput* out) {
  SimulatedSet& set = out->set;
  NormalRng tps_rng(seed, kTpsStreamKind, static_cast<std::uint32_t>(i) + 1,
                    0, 0);
  std::vector<int> read_periods;
  std::map<std::string, int> station_reading;  // readings so far
  for (std::size_t p = 0; p < s.static_periods.size(); ++p) {
    const ScenarioStaticPeriod& period = s.static_periods[p];
    if (period.readings.empty()) continue;
    read_periods.push_back(static_cast<int>(p));
    const ScenarioStation& st =
        s.stations[static_cast<std::size_t>(s.StationIndex(period.station))];
    for (const PlannedReading& pr : period.readings) {
      const TrajectoryState x = traj.At(pr.time_s);
      double azimuth_rad = 0.0;
      if (!AutocollimationAzimuth(x.C_n_b, s.delta_rad, s.epsilon_rad,
                                  s.zenith_rad, &azimuth_rad)) {
        throw InputError(s.source_file, period.line,
                         "no autocollimation possible at zenith angle " +
                             StrPrintf("%.12g", RadToGon(s.zenith_rad)) +
                             " gon with the platform's tilt in this period");
      }
      TpsReading reading;
      reading.station = st.name;
      reading.time_s = pr.time_s + set.time_origin_s;
      reading.hz_rad = WrapRad0To2Pi(azimuth_rad - st.orientation_rad +
                                     s.ac_sigma_rad * tps_rng.Normal());
      reading.v_rad = s.zenith_rad;
      reading.face = pr.face;
      const int kth = ++station_reading[st.name];
      for (const ScenarioGrossError& g : gross) {
        if (g.set != i + 1 || g.station != st.name || g.reading != kth) {
          continue;
        }
        reading.hz_rad = WrapRad0To2Pi(reading.hz_rad + g.hz_rad);
        out->gross_errors.push_back({g.set, set.name, g.station, g.reading,
                                     reading.time_s, g.hz_rad});
      }
      set.readings.push_back(reading);
    }
  }
  return read_periods;
}

// The true transfer between each two consecutive periods read.
void AddTrueTransfers(const Scenario& s, int i,
                      const std::vector<int>& read_periods, SetOutput* out) {
  for (std::size_t q = 1; q < read_periods.size(); ++q) {
    const ScenarioStaticPeriod& a =
        s.static_periods[static_cast<std::size_t>(read_periods[q - 1])];
    const ScenarioStaticPeriod& b =
        s.static_periods[static_cast<std::size_t>(read_periods[q])];
    TrueTransfer t;
    t.set = i + 1;
    t.from = a.station;
    t.to = b.station;
    t.from_period = read_periods[q - 1] + 1;
    t.to_period = read_periods[q] + 1;
    const double o_from =
        s.stations[static_cast<std::size_t>(s.StationIndex(a.station))]
            .orientation_rad;
    const double o_to =
        s.stations[static_cast<std::size_t>(s.StationIndex(b.station))]
            .orientation_rad;
    t.orientation_offset_rad =
        GonToRad(WrapGonSymmetric(RadToGon(o_to - o_from)));
    out->transfers.push_back(t);
  }
}

// Simulates set i (0-based) of n samples and writes its files.
SetOutput SimulateSet(const Scenario& s, const SimulationOptions& options,
                      std::uint64_t seed, int i, std::size_t n,
                      const std::vector<ScenarioGrossError>& gross,
                      SetProgress* progress) {
  namespace fs = std::filesystem;
  auto out_path = [&](const std::string& name) {
    return (fs::path(options.out_dir) / name).string();
  };
  SetOutput out;
  SimulatedSet& set = out.set;
  set.name = SetName(i);
  set.imu_file = set.name + "_imu.csv";
  set.tps_file = set.name + "_tps.txt";
  set.time_origin_s = s.sets.time_origin_s + i * s.sets.time_step_s;
  for (const ScenarioStaticPeriod& p : s.static_periods) {
    set.static_intervals_s.emplace_back(p.t0_s + set.time_origin_s,
                                        p.t1_s + set.time_origin_s);
  }
  const Trajectory traj = SetTrajectory(s, seed, i);
  std::unique_ptr<KvhCsvWriter> writer = SimulateImuSamples(
      s, options, seed, i, n, traj, out_path(set.imu_file), progress, &set);
  const std::vector<int> read_periods =
      SimulateReadings(s, seed, i, traj, gross, &out);
  AddTrueTransfers(s, i, read_periods, &out);
  if (writer) writer->Commit();
  if (options.write_files) WriteTpsText(out_path(set.tps_file), set.readings);
  return out;
}

}  // namespace

SimulationResult Simulate(const Scenario& scenario,
                          const SimulationOptions& options) {
  const Scenario& s = scenario;
  SimulationResult r;
  r.seed = options.seed.value_or(s.seed);
  const int num_sets = options.sets.value_or(s.sets.count);
  if (num_sets < 1 || num_sets > 99) {
    throw InputError(s.source_file, 0,
                     "number of sets from 1 to 99 expected, got " +
                         std::to_string(num_sets));
  }
  namespace fs = std::filesystem;
  if (options.write_files) {
    std::error_code ec;
    fs::create_directories(options.out_dir, ec);
    if (ec || !fs::is_directory(options.out_dir)) {
      throw InputError(options.out_dir, 0,
                       "cannot create the output folder: " + ec.message());
    }
  }
  auto out_path = [&](const std::string& name) {
    return (fs::path(options.out_dir) / name).string();
  };

  // Gross errors: the scenario's, then the random one of the options.
  std::vector<ScenarioGrossError> gross = s.gross_errors;
  for (const ScenarioGrossError& g : gross) {
    if (g.set > num_sets) {
      throw InputError(s.source_file, g.line,
                       "gross_errors: set " + std::to_string(g.set) +
                           " is beyond the " + std::to_string(num_sets) +
                           " simulated sets");
    }
  }
  if (options.random_gross_error_rad) {
    std::vector<std::pair<std::string, int>> readings;  // station, k-th
    std::map<std::string, int> count;
    for (const ScenarioStaticPeriod& p : s.static_periods) {
      for (std::size_t k = 0; k < p.readings.size(); ++k) {
        readings.emplace_back(p.station, ++count[p.station]);
      }
    }
    if (readings.empty()) {
      throw InputError(s.source_file, 0,
                       "a random gross error needs a scenario with readings");
    }
    NormalRng rng(r.seed, kGrossErrorStreamKind, 0, 0, 0);
    const int set = std::min(
        num_sets - 1, static_cast<int>(rng.Uniform() * num_sets));
    const std::size_t pick = std::min(
        readings.size() - 1,
        static_cast<std::size_t>(rng.Uniform() *
                                 static_cast<double>(readings.size())));
    ScenarioGrossError g;
    g.set = set + 1;
    g.station = readings[pick].first;
    g.reading = readings[pick].second;
    g.hz_rad = *options.random_gross_error_rad;
    gross.push_back(g);
  }

  const Trajectory base_traj(s);
  const std::map<std::string, Eigen::Vector3d> station_enu =
      StationPositions(s, base_traj);
  const std::size_t n = base_traj.num_samples();
  const long total = static_cast<long>(n) * num_sets;
  if (options.progress) options.progress(0.0);

  // The sets are independent (own random streams, own files): they run on
  // up to two threads, each set whole on one, and are gathered in set
  // order, so that results and bytes are those of one thread.
  std::vector<SetOutput> outputs(static_cast<std::size_t>(num_sets));
  SetProgress progress(options.progress, total);
  ForEachIndex(outputs.size(), [&](std::size_t i) {
    outputs[i] = SimulateSet(s, options, r.seed, static_cast<int>(i), n,
                             gross, &progress);
  });
  for (SetOutput& o : outputs) {
    r.transfers.insert(r.transfers.end(), o.transfers.begin(),
                       o.transfers.end());
    r.gross_errors.insert(r.gross_errors.end(), o.gross_errors.begin(),
                          o.gross_errors.end());
    r.total_samples += o.set.num_samples;
    r.sets.push_back(std::move(o.set));
  }
  r.station_enu_m = station_enu;
  r.campaign_yaml = CampaignYaml(s, r, station_enu);
  r.truth_json = TruthJson(s, r);
  if (options.write_files) {
    WriteFileAtomically(out_path("campaign.yaml"), r.campaign_yaml);
    WriteFileAtomically(out_path("truth.json"), r.truth_json);
  }
  if (options.progress) options.progress(1.0);
  return r;
}

}  // namespace azt
