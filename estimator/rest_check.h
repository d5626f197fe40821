// The rests' own model test, after processing: every method models a rest
// as one attitude, so a rest in which the platform still turns is a model
// error that goes straight into the transfer. Each rest is cut into
// chunks of chunk_s (1 s) and the mean rate of each chunk is compared
// with the mean rate of the rest without it: at rest they differ by noise
// alone (bias and earth rate cancel), |d|^2 / (sigma_w^2 (1/n_c + 1/n_r))
// is chi-square with 3 degrees of freedom (sigma_w from the campaign imu's
// ARW, else estimated from the log, estimator/motion_detection.h). A rest
// is rejected when any chunk exceeds the chi-square quantile at
// alpha / chunks (Bonferroni: the rest's false-alarm rate is at most
// alpha). AddRestCheckFindings treats the campaign as one family: its
// alpha (1e-3 by default) is split over all the campaign's rests, so that
// a clean campaign of any size is rejected with probability <= 1e-3. The rejection names the set, the rest, the
// chunks' time span and the IMU file (docs/rests.md).
#ifndef AZT_ESTIMATOR_REST_CHECK_H_
#define AZT_ESTIMATOR_REST_CHECK_H_

#include <cstddef>
#include <string>
#include <vector>

#include "estimator/motion_detection.h"
#include "estimator/result.h"
#include "estimator/set_data.h"

namespace azt {

struct RestCheckOptions {
  // CheckRests: per rest; AddRestCheckFindings: per campaign.
  double alpha = 1e-3;
  double chunk_s = 1.0;  // the change test's window
};

struct RestCheckResult {
  int period = -1;         // index into SetData::static_periods
  double t0_s = 0.0;       // span of the chunks that moved
  double t1_s = 0.0;
  double max_chi2 = 0.0;   // largest chunk statistic
  double threshold = 0.0;  // its quantile
};

// The rests of one set that still turn (empty: all pass). A rest with the
// batch's settle model (StaticPeriod::settle_modelled) is tested on the
// rate less the model's: per sample -theta_b (g(t_i) - g(t_i + dt_i)) / dt_i
// (the model's mean rate over the sample's interval, case axes).
std::vector<RestCheckResult> CheckRests(const SetData& set,
                                        const MotionDetectionOptions& motion,
                                        const RestCheckOptions& options);

// CheckRests for every set, as kModelRejected findings (check
// "rest_motion").
void AddRestCheckFindings(const CampaignData& data,
                          const MotionDetectionOptions& motion,
                          const RestCheckOptions& options,
                          std::vector<Finding>* findings);

// The batch's knot chain (docs/rests.md): a span at the edge of a rest
// that still turns, moved into the ride. The batch then carries it with
// knots (gyro pre-integration) and ties a reading in it to the attitude
// at the reading's own epoch.
struct KnotMove {
  std::string set;
  int set_index = -1;    // into CampaignData::sets
  int period = -1;       // the rest, index into the set's static_periods
  bool at_start = true;  // the rest's start (after a ride), else its end
  double t0_s = 0.0;     // the span moved (first to last sample)
  double t1_s = 0.0;
  std::size_t begin = 0;  // its samples [begin, end)
  std::size_t end = 0;
  double duration_s = 0.0;  // (end - begin) / rate
};

// The edge test of the knot chain: while the chunk (chunk_s) at a rest's
// start differs from the rest of the rest by more than the chi-square(3)
// quantile at alpha / (2 R) (R the campaign's rests, two edges each: the
// campaign is one family, so a clean campaign has a chunk moved with
// probability <= alpha), it is moved into the ride; the same at the end.
// Sequential: after a move the new edge chunk is tested at the same
// level. Not at the log's ends (no ride before the first rest or after
// the last: there the rest check rejects) and never below min_static_s
// of rest or 3 chunks. Shortens data's static periods; returns the moves
// in set, rest order (the moved spans of one edge merged).
std::vector<KnotMove> MoveTurningEdges(CampaignData* data,
                                       const MotionDetectionOptions& motion,
                                       const RestCheckOptions& options);

// The static periods after the knot chain: data's, shortened by moves.
void ApplyKnotMoves(const std::vector<KnotMove>& moves, CampaignData* data);

// The batch's settle model of a rest (docs/rests.md, "The settle in the
// batch"): where the detection fitted a first-order settle at the rest's
// start, the batch begins the rest at the settle's start and models the
// decay, attitude C_n_b_rest Exp(theta_b exp(-(t - t0_s) / tau_s)).
struct RestSettle {
  std::string set;
  int set_index = -1;      // into CampaignData::sets
  int period = -1;         // the rest, index into the set's static_periods
  std::size_t begin = 0;   // the rest's first sample (the settle's start)
  double t0_s = 0.0;       // its time
  double detected_t0_s = 0.0;  // where the detection began the rest
  double tau_s = 0.0;        // estimated with theta (the detection's fit
                            // where not yet adjusted)
  double tau_sigma_s = 0.0;  // its sigma
  Eigen::Vector3d theta_b_rad = Eigen::Vector3d::Zero();  // estimated
  Eigen::Vector3d theta_sigma_b_rad = Eigen::Vector3d::Zero();  // its sigma
};

// The static periods as the batch used them: the settled rests begin at
// their settle's start and carry its estimate (StaticPeriod::settle_*), so
// that CheckRests tests the rate with the model taken out.
void ApplySettles(const std::vector<RestSettle>& settles, CampaignData* data);

// One kNote per moved span (check "rest_knots": set, rest, seconds, where
// the rest now begins or ends) and a kWarning when a reading lies in a
// moved span (it is tied to the attitude at its own epoch).
void AddKnotFindings(const CampaignData& data,
                     const std::vector<KnotMove>& moves,
                     std::vector<Finding>* findings);

}  // namespace azt

#endif  // AZT_ESTIMATOR_REST_CHECK_H_
