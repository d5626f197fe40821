// Writers of the canonical file forms (docs/formats.md KVH CSV, docs/formats.md TPS
// text). The simulator writes through these, so simulated data take the same
// path through the readers as real data.
#ifndef AZT_IO_LOG_WRITER_H_
#define AZT_IO_LOG_WRITER_H_

#include <memory>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "io/imu_sample.h"
#include "io/tps_reading.h"

namespace azt {

// Streams samples into the canonical KVH 1750 CSV form:
//   KVH 1750 IMU / Data rate (Hz): R / Rotation format: RATE, then
//   Time (s),Sequence,Gyro X (deg/s),...,Accel Z (g),Temperature (C),Status
// Gyro rates are written in deg/s with 9 decimals (quantisation 1e-9 deg/s,
// far below any gyro noise), accelerations in g with 9 decimals. The
// sequence counter is written as the sample index modulo 128 unless the
// sample carries its own. Nothing appears at the path before Commit().
class KvhCsvWriter {
 public:
  KvhCsvWriter(const std::string& path, double nominal_rate_hz);
  void Write(const ImuSample& sample);
  void Commit();
  long samples_written() const { return count_; }

 private:
  AtomicOutputFile file_;
  std::string buffer_;
  long count_ = 0;
};

// Appends value in fixed notation with `decimals` decimals: the same bytes
// as std::to_chars(..., std::chars_format::fixed, decimals) (the exact
// value correctly rounded, "-" for a negative value or -0). For 0 to 9
// decimals and |value| 10^decimals < 4e15 the digits come from the double
// product value * 10^decimals, which is within half an ulp of the exact
// one; only where that leaves the rounding undecided (within an ulp of a
// tie) does std::to_chars decide. Several times faster than to_chars.
void AppendFixedDecimal(std::string* out, double value, int decimals);

// Writes TPS readings (docs/formats.md). Readings hold face-I values; a reading
// with face 2 is written as a face-II reading (Hz + 200 gon, 400 gon - V).
void WriteTpsText(const std::string& path,
                  const std::vector<TpsReading>& readings);

}  // namespace azt

#endif  // AZT_IO_LOG_WRITER_H_
