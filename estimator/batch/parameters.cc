#include "estimator/batch/parameters.h"

namespace azt {
namespace batch {

const char* ParameterUnit(ParameterKind kind) {
  switch (kind) {
    case ParameterKind::kGyroScale:
      return "1";
    case ParameterKind::kGyroBias:
    case ParameterKind::kBiasDrift:
      return "rad/s";
    case ParameterKind::kDelta:
    case ParameterKind::kEpsilon:
    case ParameterKind::kStation:
    case ParameterKind::kOccupation:
    case ParameterKind::kAttitude:
    case ParameterKind::kSettle:
      return "rad";
    case ParameterKind::kSettleTau:
      return "s";
  }
  return "rad";
}

int ParameterRegistry::Add(const ParameterBlockInfo& info,
                           const ParameterTag& tag) {
  const int b = size();
  index_[info.values] = b;
  infos_.push_back(info);
  tags_.push_back(tag);
  return b;
}

void ParameterRegistry::Clear() {
  infos_.clear();
  tags_.clear();
  index_.clear();
}

int ParameterRegistry::IndexOf(const double* values) const {
  const auto it = index_.find(values);
  return it == index_.end() ? -1 : it->second;
}

}  // namespace batch
}  // namespace azt
