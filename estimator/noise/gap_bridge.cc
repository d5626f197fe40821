#include "estimator/noise/gap_bridge.h"

#include <cmath>

namespace azt {

SequenceGapCounter::SequenceGapCounter(int counter_modulus,
                                       double nominal_rate_hz)
    : counter_(counter_modulus), nominal_rate_hz_(nominal_rate_hz) {}

long SequenceGapCounter::MissingBefore(const ImuSample& s) {
  const bool timed = rows_ > 0 && nominal_rate_hz_ > 0.0 &&
                     std::isfinite(s.time_s - previous_time_s_);
  const double steps =
      timed ? (s.time_s - previous_time_s_) * nominal_rate_hz_ : 0.0;
  const long missing = s.sequence >= 0
                           ? counter_.ObserveSequence(s.sequence, steps)
                           : counter_.ObserveTimeStep(steps);
  ++rows_;
  previous_time_s_ = s.time_s;
  return missing;
}

}  // namespace azt
