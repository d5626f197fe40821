#include "sim/planner.h"

#include <stdlib.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "estimator/batch/problem.h"
#include "estimator/campaign_processing.h"
#include "io/errors.h"
#include "sim/simulator.h"

namespace azt {
namespace {

namespace fs = std::filesystem;

// AC noise of the noise-free simulation: the campaign file needs a
// positive sigma, the readings should be the truth. 1e-10 rad = 6e-6 mgon.
constexpr double kNoiseFreeAcSigmaRad = 1e-10;

// Removes the scratch folder on every way out.
struct ScratchDir {
  fs::path path;
  bool own = false;
  ~ScratchDir() {
    if (own) {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  }
};

}  // namespace

PlanResult PlanCampaign(const Scenario& scenario, const PlanOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  Scenario truth = scenario;
  truth.imu.errors = ImuErrorSwitches{false, false, false, false,
                                      false, false, false, false};
  truth.ac_sigma_rad = kNoiseFreeAcSigmaRad;

  ScratchDir scratch;
  if (options.work_dir.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    std::string templ = std::string(tmp ? tmp : "/tmp") + "/azt_plan_XXXXXX";
    if (::mkdtemp(templ.data()) == nullptr) {
      throw InputError(templ, 0, "cannot create a scratch folder");
    }
    scratch.path = templ;
    scratch.own = true;
  } else {
    scratch.path = options.work_dir;
  }

  SimulationOptions so;
  so.sets = options.sets;
  so.out_dir = scratch.path.string();
  Simulate(truth, so);

  ProcessOptions po;
  po.method = Method::kBatch;
  LoadedCampaign loaded =
      LoadCampaignData((scratch.path / "campaign.yaml").string(), po);
  CampaignData data = loaded.data;
  // Weights of the planned campaign: the scenario's noise model.
  data.ac_sigma_rad = scenario.ac_sigma_rad;
  for (LoadedSet& s : loaded.sets) {
    if (!s.ok) throw InputError(scenario.source_file, 0, s.error);
    data.sets.push_back(std::move(s.data));
  }
  batch::BatchOptions bo;
  bo.data_snooping = false;  // noise-free: nothing to snoop
  const batch::BatchResult b = batch::RunBatch(data, bo);

  PlanResult plan;
  plan.transfers = b.transfers;
  for (const batch::StationEstimate& s : b.stations) {
    plan.stations.push_back({s.name, s.known, s.sigma_rad});
  }
  plan.delta_estimated = b.delta_estimated;
  plan.delta_sigma_rad = b.delta_sigma_rad;
  plan.messages = b.messages;
  plan.seconds = std::chrono::duration<double>(
                     std::chrono::steady_clock::now() - t0)
                     .count();
  return plan;
}

}  // namespace azt
