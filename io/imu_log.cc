#include "io/imu_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace azt {

const char* ImuLogKindName(ImuLogKind kind) {
  switch (kind) {
    case ImuLogKind::kKvhCsv:
      return "KVH 1750 CSV log";
    case ImuLogKind::kKvhBinaryA:
      return "KVH 1750 binary log, format A";
    case ImuLogKind::kKvhBinaryB:
      return "KVH 1750 binary log, format B";
  }
  return "?";
}

long ImuLogStatistics::ObserveSequence(int sequence, double expected_steps) {
  if (count_ == 0) first_sequence_ = sequence;
  if (last_sequence_ < 0 || sequence < 0) {
    last_sequence_ = sequence;
    return 0;
  }
  // Both values lie in [0, modulus): the difference minus one lies in
  // [-modulus, modulus - 2], one wrap brings it into [0, modulus).
  long missing = sequence - last_sequence_ - 1;
  if (missing < 0) missing += modulus_;
  // A gap longer than the counter's period wraps; the time step, where the
  // log has one, says how many periods were lost (only a step of half a
  // period or more can change the count).
  if (expected_steps >= 0.5 * modulus_ && std::isfinite(expected_steps)) {
    const double periods = std::round(
        (expected_steps - 1.0 - static_cast<double>(missing)) / modulus_);
    if (periods > 0.0) missing += static_cast<long>(periods) * modulus_;
  }
  last_sequence_ = sequence;
  if (missing > 0) RecordGap(missing);
  return missing;
}

long ImuLogStatistics::ObserveTimeStep(double expected_steps) {
  if (!(expected_steps >= 3.0)) return 0;
  const long missing = std::lround(expected_steps) - 1;
  RecordGap(missing);
  return missing;
}

void ImuLogStatistics::RecordGap(long count) {
  missing_ += count;
  gaps_.push_back({last_time_s_, count});
}

void ImuLogStatistics::Add(const ImuSample& s) {
  if (count_ == 0) first_time_s_ = s.time_s;
  last_time_s_ = s.time_s;
  ++count_;
  if (s.status >= 0 && s.status != kKvhStatusValid) {
    ++bad_status_;
    if (bad_status_times_s_.size() < kMaxBadStatusTimes) {
      bad_status_times_s_.push_back(s.time_s);
    }
  }
  if (std::isfinite(s.temperature_c)) {
    const double t = s.temperature_c;
    if (!has_temperature_) {
      t_min_c_ = t_max_c_ = t;
      has_temperature_ = true;
    } else {
      t_min_c_ = std::min(t_min_c_, t);
      t_max_c_ = std::max(t_max_c_, t);
    }
  }
}

void ImuLogStatistics::Append(const ImuLogStatistics& later) {
  if (later.count_ == 0) return;
  if (count_ == 0) {
    *this = later;
    return;
  }
  count_ += later.count_;
  missing_ += later.missing_;
  last_sequence_ = later.last_sequence_;
  last_time_s_ = later.last_time_s_;
  gaps_.insert(gaps_.end(), later.gaps_.begin(), later.gaps_.end());
  bad_status_ += later.bad_status_;
  for (const double t : later.bad_status_times_s_) {
    if (bad_status_times_s_.size() < kMaxBadStatusTimes) {
      bad_status_times_s_.push_back(t);
    }
  }
  if (later.has_temperature_) {
    if (!has_temperature_) {
      t_min_c_ = later.t_min_c_;
      t_max_c_ = later.t_max_c_;
      has_temperature_ = true;
    } else {
      t_min_c_ = std::min(t_min_c_, later.t_min_c_);
      t_max_c_ = std::max(t_max_c_, later.t_max_c_);
    }
  }
}

void ImuLogStatistics::Finish(double nominal_rate_hz, bool times_from_file,
                              ImuLog* log) const {
  log->nominal_rate_hz = nominal_rate_hz;
  log->sequence_gaps = static_cast<long>(gaps_.size());
  log->missing_samples = missing_;
  log->gaps = gaps_;
  log->bad_status_samples = bad_status_;
  log->bad_status_times_s = bad_status_times_s_;
  log->has_temperature = has_temperature_;
  log->temperature_min_c = t_min_c_;
  log->temperature_max_c = t_max_c_;
  log->rate_warning.clear();
  const double span_s = last_time_s_ - first_time_s_;
  if (times_from_file && count_ >= 2 && span_s > 0.0) {
    // Intervals between first and last sample, the lost ones included.
    log->measured_rate_hz = static_cast<double>(count_ - 1 + missing_) / span_s;
  } else {
    log->measured_rate_hz = nominal_rate_hz;
  }
  if (nominal_rate_hz > 0.0 && log->measured_rate_hz > 0.0) {
    const double rel = log->measured_rate_hz / nominal_rate_hz - 1.0;
    if (std::fabs(rel) > kRateWarningFraction) {
      char buf[160];
      std::snprintf(buf, sizeof(buf),
                    "measured %.1f Hz differs from nominal %g Hz by %+.2f %%",
                    log->measured_rate_hz, nominal_rate_hz, 100.0 * rel);
      log->rate_warning = buf;
    }
  }
}

}  // namespace azt
