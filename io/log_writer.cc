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

constexpr std::uint64_t kPow10Int[10] = {
    1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000};

// The 8 decimal digits of x < 10^8 as ASCII, the most significant in the
// low byte (the order in memory): 4-digit halves in 32-bit lanes, then
// 2-digit quarters in 16-bit lanes, then digits in bytes, each split by a
// multiply-and-shift division (n / 100 = n * 10486 >> 20 for n < 10^4,
// n / 10 = n * 103 >> 10 for n < 100; the masks drop the neighbouring
// lane's bits).
inline std::uint64_t EightDigitsAscii(std::uint32_t x) {
  std::uint64_t w = (x / 10000) | (std::uint64_t{x % 10000} << 32);
  const std::uint64_t hundreds = ((w * 10486) >> 20) & 0x0000007F0000007Full;
  w = hundreds | ((w - hundreds * 100) << 16);
  const std::uint64_t tens = ((w * 103) >> 10) & 0x000F000F000F000Full;
  w = tens | ((w - tens * 10) << 8);
  return w + 0x3030303030303030ull;
}

// The integer part: digits without leading zeros ("0" for 0).
inline char* WriteWhole(char* out, std::uint64_t whole) {
  if (whole < 10) {
    *out++ = static_cast<char>('0' + whole);
    return out;
  }
  char digits[24];
  char* d = digits + sizeof(digits);
  while (whole >= 100) {
    d -= 2;
    std::memcpy(d, kDigitPairs + 2 * (whole % 100), 2);
    whole /= 100;
  }
  if (whole >= 10) {
    d -= 2;
    std::memcpy(d, kDigitPairs + 2 * whole, 2);
  } else {
    *--d = static_cast<char>('0' + whole);
  }
  const std::size_t n = static_cast<std::size_t>(digits + sizeof(digits) - d);
  std::memcpy(out, d, n);
  return out + n;
}

// The fixed-point text of |value| * 10^D rounded to an integer, or nullptr
// when the rounding cannot be decided from the double product (see
// AppendFixedDecimal). Writes into buf (>= 40 bytes), returns the end.
template <int D>
char* FormatFixedFast(char* buf, double value) {
  const double a = std::fabs(value);
  const double p = a * kPow10[D];
  // p < 2^52: p - floor(p) is exact and the integer fits.
  if (!(p < 4.0e15)) return nullptr;  // also NaN
  // floor(p) (p >= 0): the truncation to an integer, exact below 2^52.
  const std::uint64_t whole_int = static_cast<std::uint64_t>(p);
  const double whole = static_cast<double>(whole_int);
  const double fraction = p - whole;
  // The product is off the exact a * 10^D by at most half an ulp of p
  // (2^-53 p; 10^D is exact); a fraction that far from 1/2 rounds the
  // same way for both. Closer to a tie: to_chars decides exactly.
  const double margin = p * 0x1p-52 + 0x1p-1074;
  if (std::fabs(fraction - 0.5) <= margin) return nullptr;
  const std::uint64_t q = whole_int + (fraction > 0.5 ? 1u : 0u);
  char* out = buf;
  if (std::signbit(value)) *out++ = '-';
  out = WriteWhole(out, q / kPow10Int[D]);
  if (D > 0) {
    // The D decimals, zeros in front: the last D of eight digits (and the
    // ninth before them); eight bytes are written, D of them kept.
    std::uint64_t decimals = q % kPow10Int[D];
    *out++ = '.';
    if (D == 9) {
      *out++ = static_cast<char>('0' + decimals / 100000000);
      decimals %= 100000000;
    }
    constexpr int kShift = D >= 8 ? 0 : 8 * (8 - D);
    const std::uint64_t text =
        EightDigitsAscii(static_cast<std::uint32_t>(decimals)) >> kShift;
    std::memcpy(out, &text, 8);
    out += D >= 8 ? 8 : D;
  }
  return out;
}

// Writes value with `decimals` decimals at p (room for 512 bytes); returns
// the end. The bytes of std::to_chars (see AppendFixedDecimal).
char* WriteFixed(char* p, double value, int decimals) {
  char* end = nullptr;
  switch (decimals) {
    case 0: end = FormatFixedFast<0>(p, value); break;
    case 1: end = FormatFixedFast<1>(p, value); break;
    case 2: end = FormatFixedFast<2>(p, value); break;
    case 3: end = FormatFixedFast<3>(p, value); break;
    case 4: end = FormatFixedFast<4>(p, value); break;
    case 5: end = FormatFixedFast<5>(p, value); break;
    case 6: end = FormatFixedFast<6>(p, value); break;
    case 7: end = FormatFixedFast<7>(p, value); break;
    case 8: end = FormatFixedFast<8>(p, value); break;
    case 9: end = FormatFixedFast<9>(p, value); break;
    default: break;
  }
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
