#include "io/log_writer.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {
namespace {

constexpr size_t kFlushBytes = 1 << 20;

void AppendFixed(std::string* out, double value, int decimals) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof(buf), value,
                                    std::chars_format::fixed, decimals);
  out->append(buf, result.ptr);
}

void AppendInt(std::string* out, long value) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof(buf), value);
  out->append(buf, result.ptr);
}

}  // namespace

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
  AppendFixed(&buffer_, s.time_s, 6);
  buffer_ += ',';
  AppendInt(&buffer_, s.sequence >= 0 ? s.sequence : count_ % 128);
  for (int k = 0; k < 3; ++k) {
    buffer_ += ',';
    AppendFixed(&buffer_, RadToDeg(s.omega_ib_c_rad_s[k]), 9);
  }
  for (int k = 0; k < 3; ++k) {
    buffer_ += ',';
    AppendFixed(&buffer_, s.f_ib_c_m_s2[k] / kStandardGravityMPerS2, 9);
  }
  buffer_ += ',';
  AppendFixed(&buffer_, std::isfinite(s.temperature_c) ? s.temperature_c : 0.0,
              2);
  buffer_ += ',';
  AppendInt(&buffer_, s.status >= 0 ? s.status : kKvhStatusValid);
  buffer_ += '\n';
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
