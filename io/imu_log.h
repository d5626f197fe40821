// An IMU log as the readers deliver it (KVH CSV, docs/formats.md; KVH binary,
// docs/formats.md): the samples in the case frame c, SI units, plus what the
// reader found out about the log (rates, gaps, CRC errors, status flags).
#ifndef AZT_IO_IMU_LOG_H_
#define AZT_IO_IMU_LOG_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "io/imu_sample.h"

namespace azt {

// How the gyro fields of a log are to be read when the file does not say
// (binary logs; a CSV log says it through its header units).
enum class RotationFormat { kRate, kDelta };

struct ImuReadOptions {
  // v_c = C_c_sensor * v_sensor (io/axis_remap.h); identity: no remap.
  Eigen::Matrix3d C_c_sensor = Eigen::Matrix3d::Identity();
  // Nominal data rate, Hz, e.g. the campaign's imu.rate_hz; > 0 overrides
  // the rate of a CSV preamble, and is the only time base of binary
  // format A. 0: not given.
  double nominal_rate_hz = 0.0;
  // Binary logs only: rates (rad/s) or delta angles (rad per sample).
  RotationFormat rotation_format = RotationFormat::kRate;
  // Binary format A without any rate: when false the reader still counts
  // the messages but gives NaN times (azt inspect); when true it is an
  // error.
  bool require_time = true;
  // CSV logs: false reads the file in blocks, true maps it into
  // memory (no copy out of the page cache, but a page fault for every
  // page; the reader falls back to blocks where mapping fails). The same
  // samples and errors either way; blocks are faster where page faults
  // are dear, as in virtual machines (benchmarks/README.md).
  bool map_file = false;
};

// A run of missing samples, found from the sequence counter (or, without
// one, from a time step of more than 1.5 nominal intervals).
struct SequenceGap {
  double time_s = 0.0;  // time of the last sample before the gap
  long count = 0;       // samples missing
};

enum class ImuLogKind { kKvhCsv, kKvhBinaryA, kKvhBinaryB };
const char* ImuLogKindName(ImuLogKind kind);

struct ImuLog {
  std::string source_path;
  ImuLogKind kind = ImuLogKind::kKvhCsv;
  std::vector<ImuSample> samples;  // case frame c, SI, in time order

  double nominal_rate_hz = 0.0;  // preamble or option; 0 unknown
  // (N - 1 + missing) / (t_last - t_first) from the file's own times; the
  // nominal rate when the file has no times. This is the rate to use.
  double measured_rate_hz = 0.0;
  // Set when nominal and measured differ by more than 0.1 %, e.g. "measured
  // 962.4 Hz differs from nominal 1000 Hz by -3.76 %".
  std::string rate_warning;
  // "" or "file:line: ..." when a truncated last row was dropped (KVH CSV).
  std::string truncation_warning;

  long sequence_gaps = 0;    // gap events
  long missing_samples = 0;  // samples lost in them
  std::vector<SequenceGap> gaps;
  long crc_errors = 0;            // binary: messages rejected by the CRC
  long skipped_bytes = 0;         // binary: bytes outside any valid message
  long truncated_tail_bytes = 0;  // binary: incomplete last message
  long bad_status_samples = 0;    // status != 0x77 (kept, flagged)
  std::vector<double> bad_status_times_s;  // the first few of them

  bool has_temperature = false;
  double temperature_min_c = 0.0;
  double temperature_max_c = 0.0;

  double duration_s() const {
    return samples.size() < 2 ? 0.0
                              : samples.back().time_s - samples.front().time_s;
  }
};

// Threshold of ImuLog::rate_warning (relative difference).
constexpr double kRateWarningFraction = 1e-3;
// How many bad-status times ImuLog keeps.
constexpr size_t kMaxBadStatusTimes = 5;

// Running statistics shared by the readers: fed one sample at a time, it
// fills the statistics fields of an ImuLog (not its samples).
class ImuLogStatistics {
 public:
  // counter_modulus: 128 (CSV) or 256 (binary).
  explicit ImuLogStatistics(int counter_modulus) : modulus_(counter_modulus) {}

  // Missing samples between the previous sequence value and `sequence`
  // (0 for the first). expected_steps > 0 is the step the times suggest
  // (time step x nominal rate); it resolves gaps longer than the counter's
  // period. Records the gap with the previous sample's time.
  long ObserveSequence(int sequence, double expected_steps);
  // Records a gap found without a sequence counter.
  void RecordGap(long count);
  // A log without a sequence counter: a time step of expected_steps (time
  // step x nominal rate) of 3 or more nominal intervals is a gap of
  // round(expected_steps) - 1 samples, recorded; returns it (0 for none).
  long ObserveTimeStep(double expected_steps);
  void Add(const ImuSample& s);

  // Appends the statistics of `later`, gathered from the samples that
  // follow this one's (a file read in parts). The step between the two
  // (its sequence gap) must be observed on this object first, as for any
  // sample.
  void Append(const ImuLogStatistics& later);
  // Sequence value of the first sample (-1 without one).
  int first_sequence() const { return first_sequence_; }

  long samples() const { return count_; }
  long missing() const { return missing_; }
  double first_time_s() const { return first_time_s_; }
  double last_time_s() const { return last_time_s_; }

  // Fills everything but samples/source/kind; times_from_file: the log has
  // its own times (else the measured rate is the nominal one).
  void Finish(double nominal_rate_hz, bool times_from_file, ImuLog* log) const;

 private:
  int modulus_;
  int last_sequence_ = -1;
  int first_sequence_ = -1;
  long count_ = 0;
  long missing_ = 0;
  double first_time_s_ = 0.0;
  double last_time_s_ = 0.0;
  std::vector<SequenceGap> gaps_;
  long bad_status_ = 0;
  std::vector<double> bad_status_times_s_;
  bool has_temperature_ = false;
  double t_min_c_ = 0.0;
  double t_max_c_ = 0.0;
};

}  // namespace azt

#endif  // AZT_IO_IMU_LOG_H_
