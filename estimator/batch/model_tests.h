// Model tests of the batch adjustment that act (issue 11; docs/model-tests.md):
// group tests beside the global test, the data-snooping stop rule, and the
// findings they give (estimator/result.h: note, warning, model rejected).
//
// GROUP TESTS. The residuals fall into groups: the AC readings of each
// station (all sets), and the IMU residuals of each set (gyro, levelling
// and the set's bias priors together; the levelling residuals alone have
// almost no redundancy, 2 residuals per rest against the rest's 2 level
// angles, so they cannot be tested as a group of their own). Each group g
// has Omega_g = sum of its squared whitened residuals and redundancy r_g
// (the sum of its redundancy numbers); its variance factor
// s_g^2 = Omega_g / r_g is tested one-sided against chi^2_{r_g} / r_g.
// Redundancy: exact for the AC readings (the redundancy numbers of the
// final adjustment); for the IMU residuals of a set, their total
// r_imu = (n - u) - sum_AC r_i is exact and is shared among the sets in
// proportion to n_imu,s - u_s + sum_{AC in s} (1 - r_i) (the set's IMU
// residuals minus its own parameters, which the set's AC readings share);
// only the few campaign parameters (calibration, stations) are apportioned
// approximately, a few dof among thousands.
//
// FAMILY-WISE ALPHA. The global test and the G group tests form one family
// with family-wise alpha_fw (BatchOptions::alpha_global, 5 %): every test
// runs at the Sidak level alpha_g = 1 - (1 - alpha_fw)^(1 / (G + 1)), so a
// clean campaign passes all of them with probability 1 - alpha_fw (the
// tests are nearly independent: disjoint residual groups).
//
// NOISE LEVEL OR MODEL. A rejected group whose variance factor stays
// below kModelErrorVarianceFactor = 4 (sigmas off by less than a factor
// two) is a noise level off: real KVH 1750s read ARW 0.62-0.71 against a
// data sheet 0.55 deg/h/sqrt(Hz), i.e. s^2 = 1.27-1.67, and no single
// reading stands out (data snooping has removed those that do). That is a
// warning; the sigmas are rescaled by s0 = sqrt(Omega / (n - u)) (never
// below 1) and both are given. Beyond a factor two the group is not noisy
// but inconsistent as a whole (a unit, a wrong model): model rejected.
//
// SNOOPING STOP RULE. Baarda's data snooping removes the reading of
// largest |w| above k = N^-1(1 - alpha0/2) (3.29 for alpha0 = 0.1 %) one at
// a time. It stops and declares the set inconsistent (model rejected,
// likely causes listed) when the next removal would take
//  * a third reading of one station in one set (kMaxRemovedPerOccupation =
//    2: one blunder per occupation is a mistake, three are a systematic
//    error of the occupation: a mislabelled station, a face-II reading not
//    reduced, a clock offset), or
//  * more than 10 % of all readings (kMaxRemovedFraction: at alpha0 =
//    0.1 % a clean campaign removes 0.1 % of its readings; 10 % is no
//    longer gross errors but a wrong model), or
//  * when after a removal the largest |w| is still above 10 in the same set
//    (kMaxWAfterRemoval: a second blunder of that size in one set is far
//    less likely than a systematic error of the set the first removal did
//    not explain; w = 10 is 5 mgon at sigma_AC 0.5; other sets: one by one).
// A set that loses every reading of a station (snooping or not) is never
// dropped silently: it is a model rejection naming set and station.
//
// PER-GROUP RESCALING. When every rejected group is the AC readings of a
// station with a noise-level factor (s_g^2 beyond its critical value but
// <= 4) and all IMU groups pass, the misfit is that station's pointing
// noise, not the whole solution's: only those readings' sigma is rescaled,
// by s_g (a warning per group, check "group_rescaled"), and the global
// s0 is not applied. The estimates stay (the weights are unchanged); their
// covariance is the one of the same estimator under the rescaled noise,
//   Q' = Q (N + sum_g (s_g^2 - 1) N_g) Q = Q + sum_g (s_g^2 - 1) sum_{k in g} q_k q_k^T,
// q_k = Q a_k with a_k the whitened design row of reading k (exact for the
// linearised adjustment), for the stations and the per-ride transfers.
// Where an IMU group fails too, the noise level is the IMU's and the
// global s0 rescales everything, as above.
#ifndef AZT_ESTIMATOR_BATCH_MODEL_TESTS_H_
#define AZT_ESTIMATOR_BATCH_MODEL_TESTS_H_

#include <map>
#include <string>
#include <vector>

#include "estimator/result.h"
#include "estimator/set_data.h"

namespace azt {
namespace batch {

struct BatchResult;

constexpr double kModelErrorVarianceFactor = 4.0;
constexpr int kMaxRemovedPerOccupation = 2;
constexpr double kMaxRemovedFraction = 0.10;
constexpr double kMaxWAfterRemoval = 10.0;

enum class ResidualGroupKind { kAcStation, kImuSet };

struct GroupTest {
  ResidualGroupKind kind = ResidualGroupKind::kAcStation;
  std::string set;      // kImuSet
  std::string station;  // kAcStation
  int residuals = 0;
  double omega = 0.0;       // sum of squared whitened residuals
  double redundancy = 0.0;  // r_g
  double variance_factor = 0.0;  // Omega_g / r_g
  double alpha = 0.0;            // per-test (Sidak) level
  double critical = 0.0;         // chi^2_{r_g, 1 - alpha} / r_g
  bool tested = false;           // r_g >= 1
  bool passed = true;
};

// Input of the group tests: every residual row of the final adjustment.
struct ResidualRow {
  ResidualGroupKind kind = ResidualGroupKind::kImuSet;
  int set = -1;          // set index; -1 for campaign priors
  std::string station;   // AC rows
  double v = 0.0;        // whitened residual
  double redundancy = -1.0;  // AC rows: the redundancy number; else -1
};

struct GroupTestInput {
  std::vector<ResidualRow> rows;
  std::vector<std::string> set_names;
  std::vector<int> set_parameters;  // u_s: tangent parameters of set s
  int num_residuals = 0;
  int num_parameters = 0;
};

struct GroupTestSummary {
  std::vector<GroupTest> groups;
  double alpha_family = 0.05;
  double alpha_test = 0.0;  // Sidak per test, the global test included
  int tests = 0;            // G + 1
};

// The group tests above at family-wise alpha_fw.
GroupTestSummary RunGroupTests(const GroupTestInput& input,
                               double alpha_family);

// What the stop rule says about removing the candidate reading.
struct SnoopingStop {
  bool stopped = false;
  std::string rule;  // "per_station", "fraction", "w_after_removal", "limit"
  std::string set, station;
  int period = -1;   // rest of the candidate reading
  double w = 0.0;    // the |w| that could not be removed
  int removed = 0;   // readings removed before the stop
  std::string message;
};

// An occupation (set, rest, station) whose every reading was removed.
struct LostOccupation {
  std::string set, station;
  int period = -1;
  int readings = 0;
};

// OCCUPATION CONSISTENCY, before the adjustment. At rest the platform does
// not turn, so the Hz readings of one station in one rest agree within
// sigma_d^2 = sigma_AC^2 + ARW^2 (span of the readings), as for the Euler
// methods' occupation spread (docs/model-tests.md). Deviations from the
// medoid (the reading closest to all others) beyond 10 sigma_d: one such
// reading is a blunder left to data snooping; two or more make the
// occupation inconsistent (face-II readings not reduced: Hz 200 gon
// apart; degrees; two stations under one name). Those readings are kept
// out of the adjustment (with them the rest's heading has no unique least
// squares fit: readings pi apart give a rank-deficient normal matrix) and
// the model is rejected, naming set, station, rest and reading.
struct InconsistentOccupation {
  std::string set, station;
  int set_index = -1;
  int period = -1;
  int readings = 0;               // of the occupation
  std::vector<int> excluded;      // indices into SetData::ac
  double worst_rad = 0.0;         // largest deviation from the medoid
  double sigma_d_rad = 0.0;
  std::string where;              // file:line of the worst reading
};

std::vector<InconsistentOccupation> FindInconsistentOccupations(
    const CampaignData& campaign);

// Removal already done: (set, station) of each reading removed so far.
// candidate: the reading snooping wants to remove next, with its w; after
// a removal `w_after_removal` is the largest |w| that remains (0 before
// the first). Returns stopped = false when the removal may go ahead.
SnoopingStop CheckSnoopingStop(
    const std::vector<std::pair<std::string, std::string>>& removed,
    const std::string& set, const std::string& station, int period, double w,
    int total_readings, bool after_removal);

// The AC-station groups whose sigma is rescaled on their own (the rule
// above): station -> s_g^2; empty when the rule does not apply.
std::map<std::string, double> AcGroupsToRescale(const GroupTestSummary& gt);

// The likely causes of a systematic misfit of the AC readings, for the
// messages ("units (Hz/V in degrees ...), face reduction, ...").
std::string LikelyCausesText();

// The findings of the batch: snooping stop, w-tests left beyond their
// critical value, group tests (noise level or model), stations that lost
// all readings of a set, removed readings (notes). Each is attached to its
// set's SetResult (when it names a set) or to the campaign; the worst
// rejection comes first. `sigma_scale` receives the rescaling factor
// (1 when the noise level was not found off).
void AddBatchFindings(const BatchResult& result, ProcessResult* process,
                      double* sigma_scale);

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_MODEL_TESTS_H_
