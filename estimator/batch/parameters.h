// The parameter blocks of one batch adjustment (problem.h) and what each
// one is: its kind, its set, station, static period or state, its size.
// Code that must treat blocks differently (the attitude manifold, the
// sigma bounds of the determinability check, units in the covariance
// report, the user's terms in an error) asks the kind, never the name; the
// names ("attitude_set01#3", "o_TOP", "gyro_scale") are for the report.
#ifndef AZT_ESTIMATOR_BATCH_PARAMETERS_H_
#define AZT_ESTIMATOR_BATCH_PARAMETERS_H_

#include <map>
#include <string>
#include <vector>

#include "estimator/batch/covariance.h"

namespace azt {
namespace batch {

enum class ParameterKind {
  kDelta,        // IMU-to-GAP1 offset delta (rad)
  kEpsilon,      // IMU-to-GAP1 edge tilt epsilon (rad)
  kGyroScale,    // gyro scale factors of the case axes (1)
  kStation,      // orientation of a station, joint adjustment (rad)
  kOccupation,   // orientation of one occupation, a set alone (rad)
  kGyroBias,     // switch-on gyro bias of a set, case frame (rad/s)
  kBiasDrift,    // Gauss-Markov bias of one segment of a set (rad/s)
  kAttitude,     // q_n_b of a rest or a knot (tangent: NED rad)
  kSettle,       // settle angle theta_b of a rest (rad, body; settle.h)
  kSettleTau,    // settle time constant tau of a rest (s; settle.h)
};

// SI unit of a kind's values: "rad", "rad/s", "s" or "1".
const char* ParameterUnit(ParameterKind kind);

// What a block is, beyond its kind.
struct ParameterTag {
  ParameterKind kind = ParameterKind::kDelta;
  int set = -1;          // campaign set index (bias, drift, attitude, occupation)
  std::string station;   // kStation, kOccupation
  int period = -1;       // kOccupation: static period (0-based)
  int index = -1;        // kAttitude: state of the set; kBiasDrift: segment;
                         // kSettle, kSettleTau: period
};

// The variable blocks of one adjustment in column order (the order of the
// covariance, covariance.h), each with its tag, and the lookup from a
// block's values to its index. Blocks held constant are not registered.
class ParameterRegistry {
 public:
  // Registers a variable block; returns its index.
  int Add(const ParameterBlockInfo& info, const ParameterTag& tag);
  void Clear();

  int size() const { return static_cast<int>(infos_.size()); }
  const std::vector<ParameterBlockInfo>& infos() const { return infos_; }
  const ParameterBlockInfo& info(int b) const { return infos_[b]; }
  const ParameterTag& tag(int b) const { return tags_[b]; }
  // Index of the block holding `values`, -1 when it is constant or absent.
  int IndexOf(const double* values) const;
  bool IsVariable(const double* values) const { return IndexOf(values) >= 0; }

 private:
  std::vector<ParameterBlockInfo> infos_;
  std::vector<ParameterTag> tags_;
  std::map<const double*, int> index_;
};

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_PARAMETERS_H_
