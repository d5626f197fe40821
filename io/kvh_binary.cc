#include "io/kvh_binary.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "io/errors.h"
#include "io/huge_pages.h"
#include "io/kvh_csv.h"
#include "models/imu_noise.h"

namespace azt {
namespace {

constexpr std::uint8_t kHeader[3] = {0xFE, 0x81, 0xFF};
constexpr std::uint8_t kFormatAByte = 0x55;
constexpr std::uint8_t kFormatBByte = 0x56;
constexpr std::size_t kBlockBytes = 1u << 20;

std::array<std::uint32_t, 256> MakeCrcTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i << 24;
    for (int k = 0; k < 8; ++k) {
      c = (c & 0x80000000u) ? (c << 1) ^ 0x04C11DB7u : (c << 1);
    }
    table[i] = c;
  }
  return table;
}

std::uint32_t Be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) |
         (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

float BeFloat(const std::uint8_t* p) {
  const std::uint32_t u = Be32(p);
  float f;
  static_assert(sizeof(f) == sizeof(u), "float must be 32 bits");
  std::memcpy(&f, &u, sizeof(f));
  return f;
}

// Header of either format at p (needs 4 bytes); returns the message length
// or 0.
std::size_t HeaderLength(const std::uint8_t* p) {
  if (p[0] != kHeader[0] || p[1] != kHeader[1] || p[2] != kHeader[2]) return 0;
  if (p[3] == kFormatAByte) return kKvhFormatABytes;
  if (p[3] == kFormatBByte) return kKvhFormatBBytes;
  return 0;
}

}  // namespace

std::uint32_t Crc32Mpeg2(const std::uint8_t* data, std::size_t n) {
  static const std::array<std::uint32_t, 256> table = MakeCrcTable();
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    crc = (crc << 8) ^ table[((crc >> 24) ^ data[i]) & 0xFFu];
  }
  return crc;
}

bool IsValidKvhMessage(const std::uint8_t* data, std::size_t available,
                       ImuLogKind* kind) {
  if (available < 4) return false;
  const std::size_t len = HeaderLength(data);
  if (len == 0 || available < len) return false;
  if (Crc32Mpeg2(data, len - 4) != Be32(data + len - 4)) return false;
  *kind = len == kKvhFormatABytes ? ImuLogKind::kKvhBinaryA
                                  : ImuLogKind::kKvhBinaryB;
  return true;
}

namespace {

// The log file, read block by block into `buf`; closed on every way out.
struct BlockedFile {
  std::FILE* file = nullptr;
  std::vector<std::uint8_t> buf = std::vector<std::uint8_t>(kBlockBytes);
  std::size_t pos = 0, end = 0;  // unread bytes: buf[pos, end)
  bool eof = false;
  long offset_of_buf = 0;  // file offset of buf[0]

  ~BlockedFile() {
    if (file != nullptr) std::fclose(file);
  }
  // Moves the unread bytes to the front and appends the next block.
  void Refill(const std::string& path) {
    std::memmove(buf.data(), buf.data() + pos, end - pos);
    offset_of_buf += static_cast<long>(pos);
    end -= pos;
    pos = 0;
    const std::size_t n = std::fread(buf.data() + end, 1, buf.size() - end, file);
    if (n == 0) {
      if (std::ferror(file)) {
        throw InputError(path, 0,
                         "read error: " + std::string(std::strerror(errno)));
      }
      eof = true;
    }
    end += n;
  }
};

// The sample of a message with a valid CRC at p (format B when b): rates
// and specific force (g to m/s^2) turned into the case frame, status,
// sequence counter, temperature; time_s is the caller's. Throws for
// non-finite values.
ImuSample DecodeMessage(const std::uint8_t* p, bool b,
                        const ImuReadOptions& options, bool identity,
                        const std::string& path, long here) {
  ImuSample s;
  Eigen::Vector3d w(BeFloat(p + 4), BeFloat(p + 8), BeFloat(p + 12));
  Eigen::Vector3d f(BeFloat(p + 16), BeFloat(p + 20), BeFloat(p + 24));
  f *= kStandardGravityMPerS2;
  const std::uint8_t* tail = p + (b ? 32 : 28);
  s.status = tail[0];
  s.sequence = tail[1];
  s.temperature_c = static_cast<float>(
      static_cast<std::int16_t>((std::uint16_t{tail[2]} << 8) | tail[3]));
  if (!(w.allFinite() && f.allFinite())) {
    throw InputError(path, 0,
                     "message at byte " + std::to_string(here) +
                         " has a valid CRC but non-finite gyro or "
                         "accelerometer values");
  }
  if (identity) {
    s.omega_ib_c_rad_s = w;
    s.f_ib_c_m_s2 = f;
  } else {
    s.omega_ib_c_rad_s = options.C_c_sensor * w;
    s.f_ib_c_m_s2 = options.C_c_sensor * f;
  }
  return s;
}

// The time of each message, and its sequence counter to the statistics:
// format B from its 32-bit microsecond stamp (wraps counted), format A
// from the count of samples (missing ones included) at the nominal rate.
struct MessageClock {
  double rate_a_hz = 0.0;
  bool require_time = false;
  std::uint64_t wraps = 0;
  std::uint32_t last_stamp_us = 0;
  double last_time_s = 0.0;

  double Stamp(const std::uint8_t* p, bool b, int sequence,
               ImuLogStatistics* stats, const std::string& path) {
    double time_s = 0.0;
    if (b) {
      const std::uint32_t stamp_us = Be32(p + 28);
      if (stats->samples() > 0 && stamp_us < last_stamp_us) ++wraps;
      last_stamp_us = stamp_us;
      time_s = 1e-6 * static_cast<double>((wraps << 32) + stamp_us);
      const double steps = (stats->samples() > 0 && rate_a_hz > 0.0)
                               ? (time_s - last_time_s) * rate_a_hz
                               : 0.0;
      stats->ObserveSequence(sequence, steps);
    } else {
      stats->ObserveSequence(sequence, 0.0);
      if (rate_a_hz > 0.0) {
        time_s = static_cast<double>(stats->samples() + stats->missing()) /
                 rate_a_hz;
      } else if (require_time) {
        throw InputError(path, 0,
                         "format A messages carry no time stamps: the data "
                         "rate is needed (campaign imu.rate_hz, or "
                         "--rate_hz)");
      } else {
        time_s = std::numeric_limits<double>::quiet_NaN();
      }
    }
    last_time_s = time_s;
    return time_s;
  }
};

// After the last message: none valid is an error; the statistics fill the
// log (rate, gaps); delta angles become rates.
void FinishLog(const std::string& path, long file_bytes,
               const ImuReadOptions& options, ImuLogStatistics* stats,
               std::vector<ImuSample>* samples, ImuLog* log) {
  if (samples->empty()) {
    throw InputError(path, 0,
                     "no valid KVH message (header FE 81 FF 55 or 56 with a "
                     "matching CRC-32/MPEG-2) in " +
                         std::to_string(file_bytes) + " bytes (" +
                         std::to_string(log->crc_errors) + " CRC errors)");
  }
  const bool b = log->kind == ImuLogKind::kKvhBinaryB;
  stats->Finish(options.nominal_rate_hz, b, log);
  if (options.rotation_format == RotationFormat::kDelta) {
    const double rate_hz = log->measured_rate_hz;
    if (!(rate_hz > 0.0)) {
      throw InputError(path, 0,
                       "delta angles need the data rate to become rates "
                       "(campaign imu.rate_hz, or --rate_hz)");
    }
    for (ImuSample& s : *samples) s.omega_ib_c_rad_s *= rate_hz;
  }
  log->samples = std::move(*samples);
}

}  // namespace

ImuLog ReadKvhBinary(const std::string& path, const ImuReadOptions& options) {
  BlockedFile in;
  in.file = std::fopen(path.c_str(), "rb");
  if (in.file == nullptr) {
    throw InputError(path, 0,
                     "cannot open: " + std::string(std::strerror(errno)));
  }
  std::fseek(in.file, 0, SEEK_END);
  const long file_bytes = std::ftell(in.file);
  std::fseek(in.file, 0, SEEK_SET);

  ImuLog log;
  log.source_path = path;
  ImuLogStatistics stats(256);
  std::vector<ImuSample> samples;
  samples.reserve(static_cast<std::size_t>(file_bytes) / kKvhFormatABytes + 16);
  AdviseHugePagesOfCapacity(samples);

  const bool identity = options.C_c_sensor == Eigen::Matrix3d::Identity();
  std::size_t format_len = 0;  // fixed by the first valid message
  long protected_until = 0;  // bytes of a rejected message: not "skipped"
  MessageClock clock;
  clock.rate_a_hz = options.nominal_rate_hz;
  clock.require_time = options.require_time;
  if (!(clock.rate_a_hz >= 0.0 && std::isfinite(clock.rate_a_hz))) {
    throw InputError(path, 0, "data rate must be a positive number of Hz");
  }

  // Scan: a header of the log's format with a matching CRC is a message;
  // anything else is skipped byte by byte (resynchronisation).
  for (;;) {
    if (in.end - in.pos < kKvhFormatBBytes && !in.eof) {
      in.Refill(path);
      continue;
    }
    const std::size_t available = in.end - in.pos;
    if (available == 0) break;
    const std::uint8_t* p = in.buf.data() + in.pos;
    const long here = in.offset_of_buf + static_cast<long>(in.pos);
    std::size_t len = available >= 4 ? HeaderLength(p) : 0;
    if (len != 0 && format_len != 0 && len != format_len) len = 0;
    if (len == 0) {
      // Not the start of a message.
      if (in.eof && available < 4 && available < format_len &&
          std::memcmp(p, kHeader, std::min<std::size_t>(available, 3)) == 0 &&
          here >= protected_until) {
        log.truncated_tail_bytes = static_cast<long>(available);
        break;
      }
      if (here >= protected_until) ++log.skipped_bytes;
      ++in.pos;
      continue;
    }
    if (available < len) {
      // Only at the end of the file: an incomplete last message.
      log.truncated_tail_bytes = static_cast<long>(available);
      break;
    }
    if (Crc32Mpeg2(p, len - 4) != Be32(p + len - 4)) {
      ++log.crc_errors;
      protected_until =
          std::max(protected_until, here + static_cast<long>(len));
      ++in.pos;  // resynchronise on the next header
      continue;
    }
    format_len = len;
    const bool b = len == kKvhFormatBBytes;
    ImuSample s = DecodeMessage(p, b, options, identity, path, here);
    s.time_s = clock.Stamp(p, b, s.sequence, &stats, path);
    stats.Add(s);
    if (samples.size() == samples.capacity()) {
      samples.reserve(samples.capacity() + samples.capacity() / 8 + 1024);
    }
    samples.push_back(s);
    log.kind = b ? ImuLogKind::kKvhBinaryB : ImuLogKind::kKvhBinaryA;
    in.pos += len;
  }
  std::fclose(in.file);
  in.file = nullptr;
  FinishLog(path, file_bytes, options, &stats, &samples, &log);
  return log;
}

}  // namespace azt
