// azt plan SCENARIO.yaml [--json F] [--sets N]: predicted sigma of every
// transfer and station of a planned campaign (sim/planner.h), no Monte
// Carlo.
#include <gflags/gflags.h>

#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/azt/command.h"
#include "apps/azt/common_flags.h"
#include "io/atomic_file.h"
#include "models/angle.h"
#include "sim/planner.h"
#include "sim/scenario.h"


namespace azt {
namespace cli {
namespace {

int RunPlan(const std::vector<std::string>& positional, const Context& ctx) {
  if (positional.size() != 1) {
    throw UsageError{"'plan' takes one SCENARIO.yaml"};
  }
  const int sets = SetsFromFlags();
  const Scenario scenario = LoadScenario(positional[0]);
  PlanOptions options;
  if (sets > 0) options.sets = sets;
  const PlanResult plan = PlanCampaign(scenario, options);

  std::ostringstream out;
  char line[256];
  out << "predicted precision of '" << scenario.name
      << "' (batch adjustment at the noise-free truth, " << plan.seconds
      << " s)\n\ntransfers (each ride on its own):\n";
  nlohmann::json transfers = nlohmann::json::array();
  for (const PlannedTransfer& t : plan.transfers) {
    std::snprintf(line, sizeof(line), "  %-8s %s -> %s: sigma %.3f mgon\n",
                  t.set.c_str(), t.from.c_str(), t.to.c_str(),
                  RadToMgon(t.sigma_rad));
    out << line;
    transfers.push_back({{"set", t.set},
                         {"from", t.from},
                         {"to", t.to},
                         {"orientation_offset_gon",
                          RadToGon(t.orientation_offset_rad)},
                         {"sigma_mgon", RadToMgon(t.sigma_rad)}});
  }
  out << "\nstations (joint adjustment of all sets):\n";
  nlohmann::json stations = nlohmann::json::object();
  for (const PlannedStation& s : plan.stations) {
    if (s.known && s.sigma_rad == 0.0) {
      std::snprintf(line, sizeof(line), "  %-8s fixed datum\n", s.name.c_str());
    } else {
      std::snprintf(line, sizeof(line), "  %-8s sigma %.3f mgon\n",
                    s.name.c_str(), RadToMgon(s.sigma_rad));
    }
    out << line;
    stations[s.name] = {{"known", s.known},
                        {"sigma_mgon", RadToMgon(s.sigma_rad)}};
  }
  if (plan.delta_estimated) {
    std::snprintf(line, sizeof(line),
                  "\nIMU-to-GAP1 offset estimated: sigma %.3f mgon\n",
                  RadToMgon(plan.delta_sigma_rad));
    out << line;
  }
  for (const std::string& m : plan.messages) out << "note: " << m << "\n";
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["method"] = "batch";
  j["transfers"] = transfers;
  j["stations"] = stations;
  if (plan.delta_estimated) {
    j["imu_to_gap1_offset_sigma_mgon"] = RadToMgon(plan.delta_sigma_rad);
  }
  j["messages"] = plan.messages;
  if (!FLAGS_json.empty()) WriteFileAtomically(FLAGS_json, j.dump(2) + "\n");
  ctx.out << out.str();
  return kExitOk;
}

}  // namespace

extern const Command kPlanCommand = {
    "plan",
    "plan SCENARIO.yaml [--json F] [--sets N]",
    "predicted sigma of a planned campaign, no Monte Carlo",
    "Simulates the scenario once without any noise and evaluates the\n"
    "covariance of the batch adjustment there: the predicted standard\n"
    "deviation of every transfer (each ride on its own) and of every\n"
    "station (joint adjustment), in seconds instead of a Monte Carlo.\n"
    "An unobservable configuration is refused (exit 1).",
    {"json", "sets"},
    &RunPlan};

}  // namespace cli
}  // namespace azt
