#include "io/log_writer.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {
namespace {

constexpr size_t kFlushBytes = 1 << 20;

// "00" "01" ... "99".
constexpr char kDigitPairs[201] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536"
    "37383940414243444546474849505152535455565758596061626364656667686970717273"
    "7475767778798081828384858687888990919293949596979899";

constexpr double kPow10[10] = {1e0, 1e1, 1e2, 1e3, 1e4,
                               1e5, 1e6, 1e7, 1e8, 1e9};

// The fixed-point text of |value| * 10^decimals rounded to an integer, or
// nullptr when the rounding cannot be decided from the double product (see
// AppendFixedDecimal). Writes into buf (>= 32 bytes), returns the end.
char* FormatFixedFast(char* buf, double value, int decimals) {
  const double a = std::fabs(value);
  const double p = a * kPow10[decimals];
  // p < 2^52: p - floor(p) is exact and the integer fits.
  if (!(p < 4.0e15)) return nullptr;  // also NaN
  const double whole = std::floor(p);
  const double fraction = p - whole;
  // The product is off the exact a * 10^decimals by at most half an ulp of
  // p (2^-53 p; 10^decimals is exact); a fraction that far from 1/2 rounds
  // the same way for both. Closer to a tie: to_chars decides exactly.
  const double margin = p * 0x1p-52 + 0x1p-1074;
  if (std::fabs(fraction - 0.5) <= margin) return nullptr;
  std::uint64_t q =
      static_cast<std::uint64_t>(whole) + (fraction > 0.5 ? 1u : 0u);
  char digits[24];
  char* d = digits + sizeof(digits);
  while (q >= 100) {
    d -= 2;
    std::memcpy(d, kDigitPairs + 2 * (q % 100), 2);
    q /= 100;
  }
  if (q >= 10) {
    d -= 2;
    std::memcpy(d, kDigitPairs + 2 * q, 2);
  } else {
    *--d = static_cast<char>('0' + q);
  }
  while (digits + sizeof(digits) - d < decimals + 1) *--d = '0';
  const long n = digits + sizeof(digits) - d;
  char* out = buf;
  if (std::signbit(value)) *out++ = '-';
  std::memcpy(out, d, static_cast<std::size_t>(n - decimals));
  out += n - decimals;
  if (decimals > 0) {
    *out++ = '.';
    std::memcpy(out, d + n - decimals, static_cast<std::size_t>(decimals));
    out += decimals;
  }
  return out;
}

// Writes value with `decimals` decimals at p (room for 512 bytes); returns
// the end. The bytes of std::to_chars (see AppendFixedDecimal).
char* WriteFixed(char* p, double value, int decimals) {
  char* end = decimals >= 0 && decimals <= 9
                  ? FormatFixedFast(p, value, decimals)
                  : nullptr;
  if (end == nullptr) {
    end = std::to_chars(p, p + 512, value, std::chars_format::fixed,
                        decimals)
              .ptr;
  }
  return end;
}

char* WriteInt(char* p, long value) {
  return std::to_chars(p, p + 24, value).ptr;
}

}  // namespace

void AppendFixedDecimal(std::string* out, double value, int decimals) {
  char buf[512];  // the largest double in fixed notation with 9 decimals
  out->append(buf, WriteFixed(buf, value, decimals));
}

KvhCsvWriter::KvhCsvWriter(const std::string& path, double nominal_rate_hz)
    : file_(path) {
  std::ostringstream head;
  head << "KVH 1750 IMU\n"
       << "Data rate (Hz): " << nominal_rate_hz << "\n"
       << "Rotation format: RATE\n"
       << "Time (s),Sequence,Gyro X (deg/s),Gyro Y (deg/s),Gyro Z (deg/s),"
          "Accel X (g),Accel Y (g),Accel Z (g),Temperature (C),Status\n";
  buffer_ = head.str();
  buffer_.reserve(kFlushBytes + 256);
}

void KvhCsvWriter::Write(const ImuSample& s) {
  // The row is formatted into a local buffer and appended once (room for
  // ten numbers of the largest size WriteFixed may write).
  char row[10 * 520];
  char* p = WriteFixed(row, s.time_s, 6);
  *p++ = ',';
  p = WriteInt(p, s.sequence >= 0 ? s.sequence : count_ % 128);
  for (int k = 0; k < 3; ++k) {
    *p++ = ',';
    p = WriteFixed(p, RadToDeg(s.omega_ib_c_rad_s[k]), 9);
  }
  for (int k = 0; k < 3; ++k) {
    *p++ = ',';
    p = WriteFixed(p, s.f_ib_c_m_s2[k] / kStandardGravityMPerS2, 9);
  }
  *p++ = ',';
  p = WriteFixed(p, std::isfinite(s.temperature_c) ? s.temperature_c : 0.0, 2);
  *p++ = ',';
  p = WriteInt(p, s.status >= 0 ? s.status : kKvhStatusValid);
  *p++ = '\n';
  buffer_.append(row, p);
  ++count_;
  if (buffer_.size() >= kFlushBytes) {
    file_.stream().write(buffer_.data(),
                         static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }
}

void KvhCsvWriter::Commit() {
  file_.stream().write(buffer_.data(),
                       static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
  file_.Commit();
}

void WriteTpsText(const std::string& path,
                  const std::vector<TpsReading>& readings) {
  std::string out = "# station  time_s   hz_gon      v_gon      face\n";
  char line[256];
  for (const TpsReading& r : readings) {
    double hz_gon = RadToGon(r.hz_rad);
    double v_gon = RadToGon(r.v_rad);
    if (r.face == 2) {
      hz_gon += 200.0;
      v_gon = 400.0 - v_gon;
    }
    hz_gon = WrapGon0To400(hz_gon);
    std::snprintf(line, sizeof(line), "%-10s %.3f %.6f %.6f %d\n",
                  r.station.c_str(), r.time_s, hz_gon, v_gon,
                  r.face == 2 ? 2 : 1);
    out += line;
  }
  WriteFileAtomically(path, out);
}

}  // namespace azt
