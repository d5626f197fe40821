// Campaign planning (paper section 1: quality prediction before going to
// the field): the predicted standard deviations of every transfer and
// station of a planned campaign, from the covariance of the batch
// adjustment evaluated at the noise-free truth — no Monte Carlo.
//
// How: the scenario is simulated once with every IMU error and the AC
// noise switched off (so the data are the truth), through the same files
// and readers as real data; the batch adjustment of estimator/batch/ then
// sits exactly at the true parameters, and its covariance — which depends
// on the geometry, the timing, the noise model (ARW, switch-on bound, AC
// sigma, accelerometer noise) and the data's Jacobian, not on the noise
// realisation — is the prediction. Its square roots are what a Monte Carlo
// of the batch method converges to when the noise model is right.
#ifndef AZT_SIM_PLANNER_H_
#define AZT_SIM_PLANNER_H_

#include <optional>
#include <string>
#include <vector>

#include "estimator/result.h"
#include "sim/scenario.h"

namespace azt {

struct PlanOptions {
  std::optional<int> sets;  // sets of the campaign; default the scenario's
  std::string work_dir;     // scratch folder; "" a fresh one under $TMPDIR
};

// A planned transfer is the batch adjustment's own (estimator/result.h):
// at the noise-free truth its orientation_offset_rad is the true offset and
// sigma_rad the predicted one, per ride.
using PlannedTransfer = TransferResult;

struct PlannedStation {
  std::string name;
  bool known = false;
  double sigma_rad = 0.0;  // predicted, joint adjustment; 0 fixed datum
};

struct PlanResult {
  std::vector<PlannedTransfer> transfers;
  std::vector<PlannedStation> stations;
  bool delta_estimated = false;
  double delta_sigma_rad = 0.0;
  std::vector<std::string> messages;  // parameters fixed, as the batch says
  double seconds = 0.0;
};

// Throws InputError when the planned campaign cannot be adjusted (an
// unobservable configuration is refused here, before anyone goes out).
PlanResult PlanCampaign(const Scenario& scenario, const PlanOptions& options);

}  // namespace azt

#endif  // AZT_SIM_PLANNER_H_
