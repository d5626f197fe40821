// Campaign data straight from the simulator, without files, for the tests
// that use the simulator as the oracle of an estimator: the scenario's
// static periods (sample ranges clamped to the set), every reading tied to
// the period that contains it, the stations with their true orientations
// as priors of the known ones.
#ifndef AZT_TESTS_SIM_CAMPAIGN_H_
#define AZT_TESTS_SIM_CAMPAIGN_H_

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "estimator/set_data.h"
#include "sim/scenario.h"
#include "sim/simulator.h"

namespace azt {
namespace test {

inline Scenario ExampleScenario(const std::string& name) {
  return LoadScenario(std::string(AZT_SOURCE_DIR) + "/examples/scenarios/" +
                      name);
}

// `sets` sets of `s` simulated with `seed`, in memory (no files, samples
// kept for SimulationToCampaign).
inline SimulationResult SimulateInMemory(const Scenario& s, int sets,
                                         std::uint64_t seed) {
  SimulationOptions options;
  options.write_files = false;
  options.keep_samples = true;
  options.sets = sets;
  options.seed = seed;
  return Simulate(s, options);
}

// Sample mean, sample standard deviation (n - 1) and root mean square.
inline double Mean(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m += x / v.size();
  return m;
}
inline double Sd(const std::vector<double>& v) {
  const double m = Mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}
inline double Rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x / v.size();
  return std::sqrt(s);
}

// Moves the samples out of `r`. The campaign's sigma_AC is the scenario's.
inline CampaignData SimulationToCampaign(const Scenario& s,
                                         SimulationResult* r) {
  CampaignData c;
  c.name = s.name;
  c.site = s.site;
  c.imu = s.imu.model;
  c.ac_sigma_rad = s.ac_sigma_rad;
  c.delta_rad = s.delta_rad;
  c.epsilon_rad = s.epsilon_rad;
  for (const ScenarioStation& st : s.stations) {
    StationPrior p;
    p.name = st.name;
    p.known = st.known;
    p.orientation_rad = st.orientation_rad;
    c.stations.push_back(p);
  }
  for (SimulatedSet& set : r->sets) {
    SetData d;
    d.name = set.name;
    d.rate_hz = s.rate_hz;
    d.samples = std::move(set.samples);
    for (const auto& iv : set.static_intervals_s) {
      StaticPeriod p;
      p.t0_s = iv.first;
      p.t1_s = iv.second;
      p.begin = static_cast<std::size_t>(
          std::ceil((iv.first - set.time_origin_s) * s.rate_hz - 1e-9));
      p.end = static_cast<std::size_t>(std::floor(
                  (iv.second - set.time_origin_s) * s.rate_hz + 1e-9)) +
              1;
      p.end = std::min(p.end, d.samples.size());
      d.static_periods.push_back(p);
    }
    for (const TpsReading& rd : set.readings) {
      AcObservation o;
      o.station = rd.station;
      o.time_s = rd.time_s;
      o.hz_rad = rd.hz_rad;
      o.v_rad = rd.v_rad;
      o.face = rd.face;
      for (std::size_t p = 0; p < d.static_periods.size(); ++p) {
        if (rd.time_s >= d.static_periods[p].t0_s &&
            rd.time_s <= d.static_periods[p].t1_s) {
          o.period = static_cast<int>(p);
        }
      }
      d.ac.push_back(o);
    }
    c.sets.push_back(std::move(d));
  }
  return c;
}

}  // namespace test
}  // namespace azt

#endif  // AZT_TESTS_SIM_CAMPAIGN_H_
