#include "io/kvh_csv.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <exception>
#include <stdexcept>
#include <thread>

#ifdef __linux__
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "io/decimal_field.h"
#include "io/errors.h"
#include "io/huge_pages.h"
#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {
namespace {

constexpr size_t kBlockBytes = 4u << 20;  // the longest line
// The block buffer's first size, doubled (up to kBlockBytes) only for a
// line that does not fit: a reader zero-fills and faults in 256 KiB, not
// 4 MiB (a campaign's sets are read by many short-lived readers).
constexpr size_t kFirstBufferBytes = 256u << 10;
constexpr int kMaxPreambleLines = 1000;

enum Role : signed char {
  kIgnore = 0,
  kTime,
  kSequence,
  kGyroX,
  kGyroY,
  kGyroZ,
  kAccelX,
  kAccelY,
  kAccelZ,
  kTemperature,
  kStatus
};

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// Lower case without blanks, underscores and hyphens: "Gyro X" -> "gyrox".
std::string Squeeze(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (!std::isspace(c) && c != '_' && c != '-') out += std::tolower(c);
  }
  return out;
}

Role RoleOfName(const std::string& squeezed) {
  static const struct {
    const char* name;
    Role role;
  } kNames[] = {
      {"time", kTime},         {"timestamp", kTime},
      {"sequence", kSequence}, {"seq", kSequence},
      {"gyrox", kGyroX},       {"gyroy", kGyroY},
      {"gyroz", kGyroZ},       {"accelx", kAccelX},
      {"accely", kAccelY},     {"accelz", kAccelZ},
      {"accx", kAccelX},       {"accy", kAccelY},
      {"accz", kAccelZ},       {"temperature", kTemperature},
      {"temp", kTemperature},  {"status", kStatus},
  };
  for (const auto& n : kNames) {
    if (squeezed == n.name) return n.role;
  }
  return kIgnore;
}

const char* const kRoleNames[] = {
    "",        "Time",    "Sequence", "Gyro X",      "Gyro Y", "Gyro Z",
    "Accel X", "Accel Y", "Accel Z",  "Temperature", "Status"};

bool ContainsNoCase(const char* b, const char* e, const char* word) {
  const size_t n = std::strlen(word);
  for (const char* p = b; p + n <= e; ++p) {
    size_t k = 0;
    while (k < n && std::tolower(static_cast<unsigned char>(p[k])) == word[k]) {
      ++k;
    }
    if (k == n) return true;
  }
  return false;
}

using detail::FieldEnd;
using detail::ParseDoubleField;
using detail::ParseIntField;
using detail::SkipBlanks;

// The largest value of an integer column: the sequence counter is 7 bits
// (KVH 1750 CSV), the status a byte.
constexpr long IntegerMax(int role) { return role == kSequence ? 127 : 255; }

// The ten columns of KVH's own layout, in its order (the logger's and
// azt simulate's): time, sequence, gyro x y z, accel x y z, temperature,
// status.
constexpr signed char kKvhOrder[10] = {kTime,   kSequence, kGyroX,  kGyroY,
                                       kGyroZ,  kAccelX,   kAccelY, kAccelZ,
                                       kTemperature, kStatus};

// A row of KVH's layout parsed by the same field parsers as the general
// loop in ParseRow, in the same order, unrolled (no per-column dispatch):
// the same values. False, with nothing reported, at the first field that
// is not a valid one (the general loop then parses the row again and
// names the field).
__attribute__((always_inline)) inline bool ParseKvhOrderRow(
    const char* p, const char* e, const char* readable_end, char sep,
    double* values, long* integers) {
  const char* q = nullptr;
  bool finite = true;
  auto number = [&](int role) __attribute__((always_inline)) {
    q = ParseDoubleField(p, e, readable_end, &values[role], &finite, sep);
    return q != nullptr && finite;
  };
  auto integer = [&](int role) __attribute__((always_inline)) {
    q = ParseIntField(p, e, readable_end, &integers[role], sep);
    return q != nullptr && integers[role] <= IntegerMax(role);
  };
  // Each field but the last ends at a separator (not the line end).
  auto next = [&]() __attribute__((always_inline)) {
    if (q == e) return false;
    p = q + 1;
    return true;
  };
  return number(kTime) && next() && integer(kSequence) && next() &&
         number(kGyroX) && next() && number(kGyroY) && next() &&
         number(kGyroZ) && next() && number(kAccelX) && next() &&
         number(kAccelY) && next() && number(kAccelZ) && next() &&
         number(kTemperature) && next() && integer(kStatus) && q == e;
}

// Units of the header's columns (in parentheses): the factor to SI, and
// for the gyros whether the columns hold angles per sample (delta).
// False for a unit not accepted.
bool TimeUnitToS(const std::string& unit, double* to_s) {
  if (unit.empty() || unit == "s" || unit == "sec") {
    *to_s = 1.0;
  } else if (unit == "ms") {
    *to_s = 1e-3;
  } else if (unit == "us" || unit == "\xc2\xb5s" || unit == "\xce\xbcs") {
    *to_s = 1e-6;
  } else {
    return false;
  }
  return true;
}

bool GyroUnitToRad(const std::string& unit, double* to_rad, bool* delta) {
  *delta = false;
  *to_rad = 1.0;
  if (unit == "deg/s" || unit == "\xc2\xb0/s" || unit == "dps") {
    *to_rad = kRadPerDeg;
  } else if (unit == "rad/s") {
    *to_rad = 1.0;
  } else if (unit == "deg" || unit == "\xc2\xb0") {
    *to_rad = kRadPerDeg;
    *delta = true;
  } else if (unit == "rad") {
    *delta = true;
  } else {
    return false;
  }
  return true;
}

bool AccelUnitToMS2(const std::string& unit, double* to_m_s2) {
  if (unit == "g") {
    *to_m_s2 = kStandardGravityMPerS2;
  } else if (unit == "m/s^2" || unit == "m/s2" || unit == "m/s\xc2\xb2" ||
             unit == "m/s/s") {
    *to_m_s2 = 1.0;
  } else {
    return false;
  }
  return true;
}

// The required columns the header lacks ("" when none): the gyros, the
// accelerometers, and a Time or Sequence column.
std::string MissingColumns(const int col_gyro[3], const int col_accel[3],
                           int col_time, int col_sequence) {
  std::string missing;
  for (int k = 0; k < 3; ++k) {
    if (col_gyro[k] < 0)
      missing +=
          std::string(missing.empty() ? "" : ", ") + kRoleNames[kGyroX + k];
    if (col_accel[k] < 0)
      missing +=
          std::string(missing.empty() ? "" : ", ") + kRoleNames[kAccelX + k];
  }
  if (col_time < 0 && col_sequence < 0) {
    missing += std::string(missing.empty() ? "" : ", ") + "Time or Sequence";
  }
  return missing;
}

// The start of the memory page holding file offset `offset` (mappings
// start at a page boundary).
size_t PageFloor(size_t offset) {
#ifdef __linux__
  static const size_t page = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
  return offset / page * page;
#else
  return offset;
#endif
}

}  // namespace


KvhCsvReader::KvhCsvReader(const ImuReadOptions& options)
    : options_(options),
      identity_remap_(options.C_c_sensor == Eigen::Matrix3d::Identity()) {}

KvhCsvReader::~KvhCsvReader() {
#ifdef __linux__
  if (map_ != nullptr) ::munmap(map_, map_bytes_);
#endif
  if (file_ != nullptr) std::fclose(file_);
}

bool KvhCsvReader::MapFile(long file_bytes) {
#ifdef __linux__
  // Mapping saves the copy of every byte out of the page cache that fread
  // makes, but faults in each page of the mapping instead; on the 2-core
  // VM of benchmarks/README.md the faults cost more (inspect and allan
  // 15-20 % more CPU mapped), so blocks are the default.
  if (!options_.map_file || file_bytes <= 0) return false;
  void* m = ::mmap(nullptr, static_cast<size_t>(file_bytes), PROT_READ,
                   MAP_PRIVATE, ::fileno(file_), 0);
  if (m == MAP_FAILED) return false;
  map_ = static_cast<char*>(m);
  map_bytes_ = static_cast<size_t>(file_bytes);
  released_ = 0;
  end_ = map_bytes_;
  eof_ = true;  // all bytes are there: NextLine never refills
  return true;
#else
  (void)file_bytes;
  return false;
#endif
}

void KvhCsvReader::ReleaseMappedBefore(size_t offset) {
#ifdef __linux__
  const size_t aligned = PageFloor(offset);
  if (aligned > released_) {
    ::madvise(map_ + released_, aligned - released_, MADV_DONTNEED);
    released_ = aligned;
  }
#else
  (void)offset;
#endif
}

void KvhCsvReader::Fail(const char* line_begin, const char* at,
                        const std::string& message) const {
  throw InputError(path_, static_cast<int>(line_), message,
                   static_cast<int>(at - line_begin) + 1);
}

void KvhCsvReader::FailField(const char* line_begin, const char* field,
                             const char* line_end, int column,
                             const char* expected) const {
  const std::string text(field, FieldEnd(field, line_end, sep_));
  std::string hint;
  if (text.find(',') != std::string::npos) {
    hint = " (a decimal comma? azt reads a decimal point)";
  }
  Fail(line_begin, field,
       column_names_[column] + ": " + expected + " expected, got '" + text +
           "'" + hint);
}

void KvhCsvReader::FailCount(const char* line_begin,
                             const char* line_end) const {
  const long fields = 1 + std::count(line_begin, line_end, sep_);
  Fail(line_begin, line_begin,
       "row has " + std::to_string(fields) + " fields; the header (" +
           std::to_string(n_columns_) + " columns) expects " +
           std::to_string(n_columns_));
}

bool KvhCsvReader::NextLine(const char** begin, const char** end) {
  for (;;) {
    char* data = map_ != nullptr ? map_ : buffer_.data();
    char* start = data + pos_;
    const void* nl = std::memchr(start, '\n', end_ - pos_);
    const char* line_end = nullptr;
    if (nl != nullptr) {
      line_end = static_cast<const char*>(nl);
      pos_ = static_cast<size_t>(line_end - data) + 1;
    } else if (eof_) {
      if (pos_ >= end_) return false;
      line_end = data + end_;
      pos_ = end_;
    }
    if (line_end != nullptr) {
      if (map_ != nullptr) {
        if (static_cast<size_t>(line_end - start) >= kBlockBytes) {
          throw InputError(path_, static_cast<int>(line_ + 1),
                           "line longer than 4 MiB; a KVH CSV row expected");
        }
        const size_t line_offset = static_cast<size_t>(start - data);
        if (line_offset >= released_ + kBlockBytes) {
          ReleaseMappedBefore(line_offset);  // the rows before this line
        }
      }
      ++line_;
      last_line_unterminated_ = nl == nullptr;
      if (line_end > start && line_end[-1] == '\r') --line_end;
      if (line_ == 1 && !part_ && line_end - start >= 3 &&
          std::memcmp(start, "\xEF\xBB\xBF", 3) == 0) {
        start += 3;  // a UTF-8 byte order mark
      }
      *begin = start;
      *end = line_end;
      return true;
    }
    // No complete line buffered: keep the partial line, read the next block.
    const size_t rest = end_ - pos_;
    std::memmove(data, start, rest);
    pos_ = 0;
    end_ = rest;
    if (end_ == buffer_.size()) {
      if (buffer_.size() >= kBlockBytes) {
        throw InputError(path_, static_cast<int>(line_ + 1),
                         "line longer than 4 MiB; a KVH CSV row expected");
      }
      buffer_.resize(std::min(2 * buffer_.size(), kBlockBytes));
      data = buffer_.data();
    }
    const size_t n = std::fread(
        data + end_, 1, std::min(buffer_.size() - end_, bytes_left_), file_);
    bytes_left_ -= n;
    if (n == 0) {
      if (std::ferror(file_)) {
        throw InputError(path_, 0,
                         "read error: " + std::string(std::strerror(errno)));
      }
      eof_ = true;
    }
    end_ += n;
  }
}

void KvhCsvReader::Open(const std::string& path) {
  path_ = path;
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) {
    throw InputError(path, 0,
                     "cannot open: " + std::string(std::strerror(errno)));
  }
  std::fseek(file_, 0, SEEK_END);
  const long file_bytes = std::ftell(file_);
  std::fseek(file_, 0, SEEK_SET);
  if (!MapFile(file_bytes)) buffer_.resize(kFirstBufferBytes);

  // Preamble: free text; "Data rate (Hz): N" and "Rotation format: X" are
  // read where present.
  double preamble_rate_hz = 0.0;
  std::string preamble_format;
  int preamble_format_line = 0;
  const char* b = nullptr;
  const char* e = nullptr;
  bool found = false;
  while (NextLine(&b, &e)) {
    // The header row names gyro and accel columns and has separators
    // (commas; else semicolons; else tabs, as spreadsheets write them); a
    // preamble sentence that mentions both without any is skipped.
    if (ContainsNoCase(b, e, "gyro") && ContainsNoCase(b, e, "accel")) {
      const size_t n = static_cast<size_t>(e - b);
      const char* found_sep = nullptr;
      for (const char c : {',', ';', '\t'}) {
        if (std::memchr(b, c, n) != nullptr) {
          sep_ = c;
          found_sep = b;
          break;
        }
      }
      if (found_sep != nullptr) {
        found = true;
        break;
      }
    }
    const std::string text(b, e);
    const std::string lower = Lower(text);
    const size_t colon = lower.find(':');
    if (lower.find("data rate") != std::string::npos &&
        colon != std::string::npos) {
      const std::string value = Trim(text.substr(colon + 1));
      double hz = 0.0;
      const auto r =
          std::from_chars(value.data(), value.data() + value.size(), hz);
      if (r.ec != std::errc() || !(std::isfinite(hz) && hz > 0.0)) {
        throw InputError(
            path_, static_cast<int>(line_),
            "data rate: a positive number of Hz expected, got '" + value + "'",
            static_cast<int>(colon) + 2);
      }
      preamble_rate_hz = hz;
    } else if (lower.find("rotation format") != std::string::npos &&
               colon != std::string::npos) {
      preamble_format = Lower(Trim(text.substr(colon + 1)));
      preamble_format_line = static_cast<int>(line_);
    }
    if (line_ >= kMaxPreambleLines) break;
  }
  if (!found) {
    throw InputError(path_, 0,
                     "no header row naming the Gyro X/Y/Z and Accel X/Y/Z "
                     "columns in the first " +
                         std::to_string(line_) +
                         " lines; not a KVH 1750 CSV log");
  }
  ParseHeader(b, e);

  nominal_rate_hz_ = options_.nominal_rate_hz > 0.0 ? options_.nominal_rate_hz
                                                    : preamble_rate_hz;
  if (!preamble_format.empty()) {
    const bool says_delta = preamble_format.find("delta") != std::string::npos;
    const bool says_rate = preamble_format.find("rate") != std::string::npos;
    if ((says_delta && !gyro_delta_) || (says_rate && gyro_delta_)) {
      throw InputError(path_, preamble_format_line,
                       "rotation format '" + preamble_format +
                           "' contradicts the gyro units of the header (line " +
                           std::to_string(line_) + ": " +
                           (gyro_delta_ ? "angles per sample" : "rates") + ")");
    }
  }
  if (col_time_ < 0 && !(nominal_rate_hz_ > 0.0)) {
    throw InputError(path_, static_cast<int>(line_),
                     "no Time column and no data rate: the preamble line "
                     "'Data rate (Hz): N' or the campaign's imu.rate_hz is "
                     "needed to time the samples");
  }
  if (gyro_delta_ && !(nominal_rate_hz_ > 0.0)) {
    throw InputError(path_, static_cast<int>(line_),
                     "gyro delta angles need the data rate to become rates: "
                     "give 'Data rate (Hz): N' in the preamble or the "
                     "campaign's imu.rate_hz");
  }

  // Row count estimate from the buffered rows' mean length.
  size_t lines = 0;
  size_t last_nl = pos_;
  const char* const data = map_ != nullptr ? map_ : buffer_.data();
  // At most one block's rows (a mapped file has all of them).
  const char* const end = data + std::min(end_, pos_ + kBlockBytes);
  for (const char* q = data + pos_;;) {
    q = static_cast<const char*>(std::memchr(q, '\n', end - q));
    if (q == nullptr) break;
    ++lines;
    last_nl = static_cast<size_t>(q - data);
    ++q;
  }
  const double consumed = static_cast<double>(DataOffset());
  const double remaining =
      std::max(0.0, static_cast<double>(file_bytes) - consumed);
  if (lines > 0) {
    const double mean_row = static_cast<double>(last_nl + 1 - pos_) / lines;
    estimated_rows_ = static_cast<size_t>(remaining / mean_row * 1.02) + 16;
  } else {
    estimated_rows_ = 16;
  }
}

void KvhCsvReader::ParseHeader(const char* b, const char* e) {
  const char* p = b;
  int index = 0;
  for (;;) {
    const char* fe = FieldEnd(p, e, sep_);
    const std::string field = Trim(std::string(p, fe));
    std::string name = field, unit;
    const size_t open = field.find('(');
    if (open != std::string::npos) {
      const size_t close = field.find(')', open);
      if (close == std::string::npos) {
        Fail(b, p,
             "header column '" + field + "': ')' expected after the unit");
      }
      name = field.substr(0, open);
      unit = Squeeze(field.substr(open + 1, close - open - 1));
    }
    const Role role = RoleOfName(Squeeze(name));
    column_names_.push_back(field);
    role_.push_back(role);
    auto fail_unit = [&](const char* expected) {
      Fail(b, p,
           "header column '" + field + "': unit " + expected +
               " expected in parentheses");
    };
    auto set = [&](int* col) {
      if (*col >= 0) {
        Fail(b, p,
             std::string("header names the ") + kRoleNames[role] +
                 " column twice (columns " + std::to_string(*col + 1) +
                 " and " + std::to_string(index + 1) + ")");
      }
      *col = index;
    };
    switch (role) {
      case kTime:
        set(&col_time_);
        if (!TimeUnitToS(unit, &time_to_s_)) fail_unit("s, ms or us");
        break;
      case kSequence:
        set(&col_sequence_);
        break;
      case kGyroX:
      case kGyroY:
      case kGyroZ: {
        set(&col_gyro_[role - kGyroX]);
        bool delta = false;
        double to_rad = 1.0;
        if (!GyroUnitToRad(unit, &to_rad, &delta)) {
          fail_unit("deg/s, rad/s, deg or rad");
        }
        if (role != kGyroX &&
            (delta != gyro_delta_ || to_rad != gyro_to_rad_) &&
            col_gyro_[0] >= 0) {
          Fail(b, p,
               "header column '" + field +
                   "': all gyro columns must have the same unit");
        }
        gyro_delta_ = delta;
        gyro_to_rad_ = to_rad;
        break;
      }
      case kAccelX:
      case kAccelY:
      case kAccelZ: {
        set(&col_accel_[role - kAccelX]);
        double to_m_s2 = 1.0;
        if (!AccelUnitToMS2(unit, &to_m_s2)) fail_unit("g or m/s^2");
        if (role != kAccelX && to_m_s2 != accel_to_m_s2_ &&
            col_accel_[0] >= 0) {
          Fail(b, p,
               "header column '" + field +
                   "': all accelerometer columns must have the same unit");
        }
        accel_to_m_s2_ = to_m_s2;
        break;
      }
      case kTemperature:
        set(&col_temperature_);
        break;
      case kStatus:
        set(&col_status_);
        break;
      case kIgnore:
        break;
    }
    ++index;
    if (fe == e) break;
    p = fe + 1;
  }
  n_columns_ = index;
  kvh_order_ = role_.size() == sizeof(kKvhOrder) &&
               std::equal(role_.begin(), role_.end(), std::begin(kKvhOrder));
  const std::string missing =
      MissingColumns(col_gyro_, col_accel_, col_time_, col_sequence_);
  if (!missing.empty()) {
    throw InputError(path_, static_cast<int>(line_),
                     "header row lacks the column(s) " + missing +
                         "; required: Gyro X/Y/Z, Accel X/Y/Z and Time or "
                         "Sequence");
  }
}

bool KvhCsvReader::ParseRow(const char* b, const char* e, ImuSample* sample) {
  // The fields by role: numbers, integers and where each began.
  double values[kStatus + 1] = {};
  values[kTemperature] = std::numeric_limits<double>::quiet_NaN();
  long integers[kStatus + 1];
  integers[kSequence] = -1;
  integers[kStatus] = -1;
  const char* starts[kStatus + 1];
  starts[kTime] = b;
  constexpr unsigned kIntegerRoles = (1u << kSequence) | (1u << kStatus);

  // Fast paths inline, error paths out of line (FailField, FailCount).
  const char* const readable_end =
      map_ != nullptr ? map_ + map_bytes_ : buffer_.data() + buffer_.size();
  const char* p = b;
  if (kvh_order_ &&
      ParseKvhOrderRow(b, e, readable_end, sep_, values, integers)) {
    p = e;  // every field read, the last one ending the line
  } else {
    // Any layout, and the rows of KVH's that the unrolled path left: the
    // fields by column, a bad one named.
    for (int c = 0; c < n_columns_; ++c) {
      if (c > 0) {
        if (__builtin_expect(p >= e, 0)) FailCount(b, e);
        ++p;  // the comma
      }
      const int role = role_[c];
      starts[role] = p;
      if ((kIntegerRoles >> role) & 1u) {
        long* v = &integers[role];
        const long hi = IntegerMax(role);
        const char* q = ParseIntField(p, e, readable_end, v, sep_);
        if (__builtin_expect(q == nullptr || *v > hi, 0)) {
          FailField(b, p, e, c,
                    role == kSequence ? "an integer in 0..127"
                                      : "an integer in 0..255");
        }
        p = q;
      } else if (role != kIgnore) {
        bool finite = true;
        const char* q = ParseDoubleField(p, e, readable_end, &values[role],
                                         &finite, sep_);
        if (__builtin_expect(q == nullptr, 0)) {
          FailField(b, p, e, c, "a number");
        }
        if (__builtin_expect(!finite, 0)) {
          FailField(b, p, e, c, "a finite number");
        }
        p = q;
      } else {
        p = FieldEnd(p, e, sep_);
      }
    }
  }
  const double time_value = values[kTime];
  const char* const time_field = starts[kTime];
  const long sequence = integers[kSequence];
  const long status = integers[kStatus];
  const double temperature = values[kTemperature];
  const double* const gyro = &values[kGyroX];
  const double* const accel = &values[kAccelX];
  if (p != e) FailCount(b, e);

  const bool first = stats_.samples() == 0;
  double t_s = 0.0;
  if (col_time_ >= 0) {
    t_s = time_value * time_to_s_;
    if (!first && !(t_s > last_time_s_)) {
      char buf[160];
      std::snprintf(buf, sizeof(buf),
                    "time %.6f s is not after the previous row's %.6f s "
                    "(times must increase)",
                    t_s, last_time_s_);
      Fail(b, time_field, buf);
    }
  }
  if (col_sequence_ >= 0) {
    const double steps = (col_time_ >= 0 && !first && nominal_rate_hz_ > 0.0)
                             ? (t_s - last_time_s_) * nominal_rate_hz_
                             : 0.0;
    stats_.ObserveSequence(static_cast<int>(sequence), steps);
  } else if (!first && nominal_rate_hz_ > 0.0) {
    stats_.ObserveTimeStep((t_s - last_time_s_) * nominal_rate_hz_);
  }
  if (col_time_ < 0) {
    t_s = static_cast<double>(stats_.samples() + stats_.missing()) /
          nominal_rate_hz_;
  }
  last_time_s_ = t_s;

  const double gyro_factor =
      gyro_delta_ ? gyro_to_rad_ * nominal_rate_hz_ : gyro_to_rad_;
  sample->time_s = t_s;
  Eigen::Vector3d w(gyro[0] * gyro_factor, gyro[1] * gyro_factor,
                    gyro[2] * gyro_factor);
  Eigen::Vector3d f(accel[0] * accel_to_m_s2_, accel[1] * accel_to_m_s2_,
                    accel[2] * accel_to_m_s2_);
  if (identity_remap_) {
    sample->omega_ib_c_rad_s = w;
    sample->f_ib_c_m_s2 = f;
  } else {
    sample->omega_ib_c_rad_s = options_.C_c_sensor * w;
    sample->f_ib_c_m_s2 = options_.C_c_sensor * f;
  }
  sample->temperature_c = static_cast<float>(temperature);
  sample->status = static_cast<std::int16_t>(status);
  sample->sequence = static_cast<std::int16_t>(sequence);
  stats_.Add(*sample);
  return true;
}

bool KvhCsvReader::Next(ImuSample* sample) {
  if (file_ == nullptr)
    throw std::logic_error("KvhCsvReader::Next before Open");
  const char* b = nullptr;
  const char* e = nullptr;
  do {
    if (!NextLine(&b, &e)) return false;
  } while (SkipBlanks(b, e) == e);  // blank lines hold no data
  try {
    ParseRow(b, e, sample);
  } catch (const InputError& error) {
    // A power cut ends a log mid-row: the last row is short (fewer fields
    // than the header) or lacks its line end. That row is dropped with a
    // warning and the rows before it are used; a broken row anywhere else,
    // or a complete last row with a bad value, stays an error.
    const long fields = 1 + std::count(b, e, sep_);
    const bool short_row = fields < n_columns_ || last_line_unterminated_;
    const long row_line = line_;
    const char* nb = nullptr;
    const char* ne = nullptr;
    bool last = true;
    while (NextLine(&nb, &ne)) {
      if (SkipBlanks(nb, ne) != ne) {
        last = false;
        break;
      }
    }
    if (!(short_row && last && at_file_end_)) throw;
    truncated_line_ = row_line;
    truncated_fields_ = fields;
    truncated_reason_ = error.message();
    truncation_warning_ = TruncationWarning(row_line, stats_.samples());
    return false;
  }
  return true;
}

std::string KvhCsvReader::TruncationWarning(long line,
                                            long rows_before) const {
  return path_ + ":" + std::to_string(line) + ": the last row is truncated (" +
         std::to_string(truncated_fields_) + " of " +
         std::to_string(n_columns_) +
         " fields; the log ends mid-row, as after a power cut) and is not "
         "used; the " +
         std::to_string(rows_before) + " rows before it are (" +
         truncated_reason_ + ")";
}

ImuLog KvhCsvReader::Summary() const {
  ImuLog log;
  log.source_path = path_;
  log.kind = ImuLogKind::kKvhCsv;
  stats_.Finish(nominal_rate_hz_, col_time_ >= 0, &log);
  log.truncation_warning = truncation_warning_;
  return log;
}

long KvhCsvReader::DataOffset() const {
  if (map_ != nullptr) return static_cast<long>(pos_);
  return std::ftell(file_) - static_cast<long>(end_ - pos_);
}

void KvhCsvReader::LimitTo(long end_offset) {
  at_file_end_ = false;
  if (map_ != nullptr) {
    end_ = std::min(end_, static_cast<size_t>(end_offset));
    return;
  }
  const long buffered_end = std::ftell(file_);  // file offset of end_
  if (end_offset >= buffered_end) {
    bytes_left_ = static_cast<size_t>(end_offset - buffered_end);
  } else {
    // The limit lies inside the block read with the header.
    end_ = static_cast<size_t>(static_cast<long>(end_) -
                               (buffered_end - end_offset));
    bytes_left_ = 0;
  }
}

void KvhCsvReader::OpenPart(const KvhCsvReader& first, long begin_offset) {
  options_ = first.options_;
  identity_remap_ = first.identity_remap_;
  path_ = first.path_;
  sep_ = first.sep_;
  n_columns_ = first.n_columns_;
  col_time_ = first.col_time_;
  col_sequence_ = first.col_sequence_;
  col_temperature_ = first.col_temperature_;
  col_status_ = first.col_status_;
  for (int k = 0; k < 3; ++k) {
    col_gyro_[k] = first.col_gyro_[k];
    col_accel_[k] = first.col_accel_[k];
  }
  role_ = first.role_;
  kvh_order_ = first.kvh_order_;
  column_names_ = first.column_names_;
  time_to_s_ = first.time_to_s_;
  gyro_to_rad_ = first.gyro_to_rad_;
  gyro_delta_ = first.gyro_delta_;
  accel_to_m_s2_ = first.accel_to_m_s2_;
  nominal_rate_hz_ = first.nominal_rate_hz_;
  part_ = true;
  file_ = std::fopen(path_.c_str(), "rb");
  if (file_ == nullptr || std::fseek(file_, 0, SEEK_END) != 0) {
    throw InputError(path_, 0,
                     "cannot open: " + std::string(std::strerror(errno)));
  }
  if (MapFile(std::ftell(file_))) {
    pos_ = static_cast<size_t>(begin_offset);
    released_ = PageFloor(pos_);
    return;
  }
  if (std::fseek(file_, begin_offset, SEEK_SET) != 0) {
    throw InputError(path_, 0,
                     "cannot open: " + std::string(std::strerror(errno)));
  }
  buffer_.resize(kFirstBufferBytes);
}

bool KvhCsvReader::AppendPart(const KvhCsvReader& later,
                              const ImuSample& later_first) {
  const long rows_before = stats_.samples();
  if (later.stats_.samples() > 0 && rows_before > 0) {
    // The first row of `later` as ParseRow sees it after this one's last
    // (the parts exist only for logs with a Time column).
    const double t_s = later_first.time_s;
    if (!(t_s > last_time_s_)) return false;
    if (col_sequence_ >= 0) {
      const double steps =
          nominal_rate_hz_ > 0.0 ? (t_s - last_time_s_) * nominal_rate_hz_
                                 : 0.0;
      stats_.ObserveSequence(later.stats_.first_sequence(), steps);
    } else if (nominal_rate_hz_ > 0.0) {
      stats_.ObserveTimeStep((t_s - last_time_s_) * nominal_rate_hz_);
    }
  }
  stats_.Append(later.stats_);
  if (later.stats_.samples() > 0) last_time_s_ = later.last_time_s_;
  if (!later.truncation_warning_.empty()) {
    truncated_line_ = line_ + later.truncated_line_;
    truncated_fields_ = later.truncated_fields_;
    truncated_reason_ = later.truncated_reason_;
    truncation_warning_ =
        TruncationWarning(truncated_line_, rows_before + later.stats_.samples());
  }
  line_ += later.line_;
  return true;
}

namespace {

// Faults in the pages of up to `rows` samples past the end of *samples
// (within its capacity) without writing them (Linux 5.14 and later; a
// no-op elsewhere or where the kernel does not know the advice).
void PrefaultTail(std::vector<ImuSample>* samples, size_t rows) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  constexpr std::uintptr_t kPage = 4096;
  rows = std::min(rows, samples->capacity() - samples->size());
  const auto b = reinterpret_cast<std::uintptr_t>(samples->data() +
                                                  samples->size());
  const std::uintptr_t e = b + rows * sizeof(ImuSample);
  const std::uintptr_t ab = (b + kPage - 1) & ~(kPage - 1);
  if (e > ab + kPage) {
    ::madvise(reinterpret_cast<void*>(ab), (e - ab) & ~(kPage - 1),
              MADV_POPULATE_WRITE);
  }
#else
  (void)samples;
  (void)rows;
#endif
}

// Reads all rows of `reader` into *samples (parsed in place, no copy).
// The pages ahead are faulted in 2 MiB at a time, one system call each,
// rather than one fault per 4 KiB page as the rows reach them (the
// faults were a tenth of the batch run on a virtual machine); never more
// than that beyond the rows read, so memory follows the samples.
void ReadRows(KvhCsvReader* reader, std::vector<ImuSample>* samples) {
  constexpr size_t kPrefaultRows = (size_t{2} << 20) / sizeof(ImuSample);
  size_t faulted = samples->size();  // rows below this have their pages
  for (;;) {
    // Grow by 1/8 rather than doubling when the estimate was short, so that
    // memory stays near the samples' own size.
    if (samples->size() == samples->capacity()) {
      samples->reserve(samples->capacity() + samples->capacity() / 8 + 1024);
      AdviseHugePagesOfCapacity(*samples);
      faulted = samples->size();
    }
    if (samples->size() >= faulted) {
      PrefaultTail(samples, kPrefaultRows);
      faulted = samples->size() + kPrefaultRows;
    }
    samples->emplace_back();
    if (!reader->Next(&samples->back())) {
      samples->pop_back();
      break;
    }
  }
}

// File offset of the first line start at or after `target` (a line ends
// just before it); -1 when there is none before the end of the file.
long LineStartAtOrAfter(const std::string& path, long target) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return -1;
  long found = -1;
  if (std::fseek(f, target - 1, SEEK_SET) == 0) {
    std::vector<char> block(1u << 16);
    long offset = target - 1;
    for (int k = 0; k < 64 && found < 0; ++k) {
      const size_t n = std::fread(block.data(), 1, block.size(), f);
      if (n == 0) break;
      const void* nl = std::memchr(block.data(), '\n', n);
      if (nl != nullptr) {
        found = offset + (static_cast<const char*>(nl) - block.data()) + 1;
      }
      offset += static_cast<long>(n);
    }
  }
  std::fclose(f);
  return found;
}

}  // namespace

long KvhCsvSplitOffset(const KvhCsvReader& opened, const std::string& path,
                       double split_fraction, size_t min_parallel_bytes) {
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  if (probe == nullptr) return -1;
  std::fseek(probe, 0, SEEK_END);
  const long file_bytes = std::ftell(probe);
  std::fclose(probe);
  const long data_begin = opened.DataOffset();
  const long data_bytes = file_bytes - data_begin;
  if (!opened.has_time_column() || data_bytes <= 0 ||
      static_cast<size_t>(data_bytes) < min_parallel_bytes) {
    return -1;
  }
  const long split = LineStartAtOrAfter(
      path, data_begin + std::max(1L, static_cast<long>(split_fraction *
                                                         data_bytes)));
  return split < file_bytes ? split : -1;
}

void RethrowPartError(const std::exception_ptr& error, long lines_before) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    if (e.line() <= 0) throw;
    throw InputError(e.file(), static_cast<int>(lines_before + e.line()),
                     e.message(), e.column());
  }
}

namespace {

ImuLog FinishLog(const KvhCsvReader& reader, std::vector<ImuSample> samples) {
  ImuLog log = reader.Summary();
  log.truncation_warning = reader.truncation_warning();
  if (reader.delta_angles() && reader.has_time_column() &&
      log.measured_rate_hz > 0.0) {
    // The streaming reader scaled delta angles with the nominal rate.
    const double rescale = log.measured_rate_hz / reader.nominal_rate_hz();
    for (ImuSample& x : samples) x.omega_ib_c_rad_s *= rescale;
  }
  log.samples = std::move(samples);
  return log;
}

}  // namespace

ImuLog ReadKvhCsvInParts(const std::string& path,
                         const ImuReadOptions& options, double split_fraction,
                         size_t min_parallel_bytes) {
  KvhCsvReader first(options);
  first.Open(path);
  // The two parts' sample vectors on cache lines of their own (each
  // vector's end is written at every row by its thread).
  struct alignas(128) Samples {
    std::vector<ImuSample> v;
  } first_part, second_part;
  std::vector<ImuSample>& samples = first_part.v;
  samples.reserve(first.EstimatedRows());
  AdviseHugePagesOfCapacity(samples);

  const long split =
      KvhCsvSplitOffset(first, path, split_fraction, min_parallel_bytes);
  if (split < 0) {
    ReadRows(&first, &samples);
    return FinishLog(first, std::move(samples));
  }

  // Two parts: the rows after `split` on a second thread into their own
  // vector, the first part here, then joined in order.
  const long data_begin = first.DataOffset();
  long file_bytes = split;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    std::fseek(f, 0, SEEK_END);
    file_bytes = std::ftell(f);
    std::fclose(f);
  }
  first.LimitTo(split);
  KvhCsvReader second(options);
  second.OpenPart(first, split);
  std::vector<ImuSample>& second_samples = second_part.v;
  std::exception_ptr second_error;
  const double second_share = static_cast<double>(file_bytes - split) /
                              static_cast<double>(file_bytes - data_begin);
  std::thread worker([&]() {
    try {
      second_samples.reserve(
          static_cast<size_t>(second_share * first.EstimatedRows()) + 1024);
      AdviseHugePagesOfCapacity(second_samples);
      ReadRows(&second, &second_samples);
    } catch (...) {
      second_error = std::current_exception();
    }
  });
  try {
    ReadRows(&first, &samples);
    // While the second part may still be parsed: the pages its samples
    // will be copied to, faulted in now rather than during the copy.
    PrefaultTail(&samples, static_cast<size_t>(second_share *
                                               first.EstimatedRows()));
  } catch (const InputError&) {
    worker.join();
    // The first part's error is the earlier one; only when nothing but
    // blank lines follow the split could its last row be the log's
    // truncated tail, which one pass decides.
    if (second_error || !second_samples.empty()) throw;
    return ReadKvhCsvInParts(path, options, split_fraction, ~size_t{0});
  } catch (...) {
    worker.join();
    throw;
  }
  worker.join();
  if (second_error) RethrowPartError(second_error, first.line());
  if (!first.AppendPart(second, second_samples.empty()
                                    ? ImuSample()
                                    : second_samples.front())) {
    // Time order broken at the split: one pass names the row exactly.
    return ReadKvhCsvInParts(path, options, split_fraction, ~size_t{0});
  }
  if (samples.capacity() - samples.size() < second_samples.size()) {
    samples.reserve(samples.size() + second_samples.size());
  }
  samples.insert(samples.end(), second_samples.begin(), second_samples.end());
  second_samples = std::vector<ImuSample>();
  return FinishLog(first, std::move(samples));
}

ImuLog ReadKvhCsv(const std::string& path, const ImuReadOptions& options) {
  const bool two_cores = std::thread::hardware_concurrency() >= 2;
  return ReadKvhCsvInParts(path, options, 0.5,
                           two_cores ? kKvhCsvParallelBytes : ~size_t{0});
}

}  // namespace azt
