// Reader of KVH 1750 logs in CSV form (docs/formats.md).
//
// Fields are separated by commas, or by semicolons or tabs (as spreadsheet
// programs write CSV in locales with a decimal comma); the header row's
// separator is used for the whole file. Numbers have a decimal point; a
// decimal comma is named as such in the message. A UTF-8 byte order mark
// at the start is ignored.
//
// Free-text preamble lines, one header row, data rows. The header row is
// the first row that names gyro and accelerometer columns; columns are
// found by name (case-insensitive: Time, Sequence, Gyro X/Y/Z, Accel X/Y/Z,
// Temperature, Status; other columns are ignored), units from the
// parentheses:
//   gyro   deg/s, rad/s (rates) or deg, rad (delta angles per sample)
//   accel  g (standard gravity 9.80665 m/s^2), m/s^2 (m/s2, m/s²)
//   time   s (also ms, us)
// Times come from the Time column as written (absolute Unix times stay
// absolute); without one from the Sequence counter (0-127, wrapping) and the
// nominal rate: t = (received + missing samples before) / rate, from 0.
// The preamble line "Data rate (Hz): N" gives the nominal rate unless
// ImuReadOptions::nominal_rate_hz overrides it.
//
// Delta angles are turned into rates: omega = delta * f. The streaming
// reader uses the nominal rate f; ReadKvhCsv rescales to the measured rate
// when the log has a Time column, so that integrating omega over the
// measured sample interval 1/f returns exactly the logged delta angles.
//
// Rate measurement: f_measured = (N - 1 + missing) / (t_last - t_first),
// gaps from the Sequence counter (a step of more than 128 samples resolved
// with the time step). Without a Sequence column a gap is recognised only
// from a time step of 3 or more nominal intervals (PC time stamps jitter by
// up to one interval; smaller losses then show only as a lower measured
// rate).
//
// Any broken row (wrong field count, not a number, NaN/inf, time not
// increasing, sequence outside 0-127) is an InputError naming the file,
// the physical line (1-based), the character column and what was expected.
// Except a truncated last row (fewer fields than the header, or no line
// end, and nothing but blank lines after it), as a power cut leaves it:
// that row is dropped, the rows before it are used, and
// truncation_warning() / ImuLog::truncation_warning says which line.
//
// Performance: the file is read in blocks (256 KiB, more for a longer
// line) and parsed in place, or mapped into memory on request
// (ImuReadOptions::map_file); lines are found with memchr (vectorised in
// glibc), the common forms (printf's %.9e from one SSE2 register,
// [+-]I.F[e±XX] up to 15 digits, short integers) converted without a loop
// (io/decimal_field.h, docs/performance.md). Decimals with up to 19
// significant digits, with or without an exponent ("-0.001320000",
// "-1.320000000e-03"), are converted by one multiplication or division by
// an exact power of ten (Clinger's fast path) where the mantissa is below
// 2^53, else, for powers of ten up to 10^+-27, by one 128-bit product or
// quotient rounded once; both are correctly rounded and so equal to
// strtod and std::from_chars (tested). Anything else (20 significant
// digits or more, subnormals, large exponents) goes to std::from_chars.
// ReadKvhCsv parses a large log in two parts on two threads (see there).
// It reserves the sample vector from the file size, so memory stays near
// the samples' own size (64 B each; 1.5 x while the second part's samples
// are appended). Figures: benchmarks/README.md, docs/performance.md.
#ifndef AZT_IO_KVH_CSV_H_
#define AZT_IO_KVH_CSV_H_

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "io/imu_log.h"
#include "io/imu_sample.h"

namespace azt {

// Cache-line aligned: the readers of a file's two parts run on two threads
// and write their position and statistics at every row; sharing a line,
// they would make it bounce between the cores.
class alignas(128) KvhCsvReader {
 public:
  explicit KvhCsvReader(const ImuReadOptions& options = ImuReadOptions());
  ~KvhCsvReader();
  KvhCsvReader(const KvhCsvReader&) = delete;
  KvhCsvReader& operator=(const KvhCsvReader&) = delete;

  // Opens the file and reads preamble and header; throws InputError.
  void Open(const std::string& path);
  // The next data row as a sample (case frame, SI); false at the end of the
  // file. Throws InputError on a broken row.
  bool Next(ImuSample* sample);
  // Statistics of the rows read so far (samples left empty).
  ImuLog Summary() const;

  // Rows to expect, from the file size and the first rows' length (an
  // estimate within a few per cent on a regular log).
  size_t EstimatedRows() const { return estimated_rows_; }
  double nominal_rate_hz() const { return nominal_rate_hz_; }
  bool has_time_column() const { return col_time_ >= 0; }
  bool has_sequence_column() const { return col_sequence_ >= 0; }
  bool delta_angles() const { return gyro_delta_; }
  // Physical line number of the last line read (1-based).
  long line() const { return line_; }
  // Field separator found in the header row: ',', ';' or '\t'.
  char separator() const { return sep_; }
  // "" or "file:line: the last row is truncated ..." (see above).
  const std::string& truncation_warning() const { return truncation_warning_; }

  // Parts of one file read on separate threads (ReadKvhCsv). A part is a
  // byte range [begin, end) of the data rows, both at line boundaries.
  // File offset of the next data byte after Open (the first data row).
  long DataOffset() const;
  // Stops this reader at file offset end_offset (a line start at or after
  // DataOffset()); the rows up to it are then not the file's last ones, so
  // a short row there is an error, not a truncated tail.
  void LimitTo(long end_offset);
  // Opens the rows from begin_offset (a line start) to the end of the file
  // with the header of `first`, an opened reader of the same file. Its line
  // numbers count from begin_offset (line 1 is the line starting there).
  void OpenPart(const KvhCsvReader& first, long begin_offset);
  // Takes over the statistics of `later`, the part that follows this one,
  // as if its rows had been read by this reader; `later_first` is its
  // first sample. False, with nothing changed, when the rows at the
  // boundary break the time order (the caller reads the file in one part
  // to report it as Next does).
  bool AppendPart(const KvhCsvReader& later, const ImuSample& later_first);

 private:
  bool NextLine(const char** begin, const char** end);
  // Parses one non-blank data row into *sample; throws InputError.
  bool ParseRow(const char* begin, const char* end, ImuSample* sample);
  void ParseHeader(const char* begin, const char* end);
  [[noreturn]] void Fail(const char* line_begin, const char* at,
                         const std::string& message) const;
  [[noreturn]] __attribute__((noinline, cold)) void FailField(
      const char* line_begin, const char* field, const char* line_end,
      int column, const char* expected) const;
  [[noreturn]] __attribute__((noinline, cold)) void FailCount(
      const char* line_begin, const char* line_end) const;

  ImuReadOptions options_;
  bool identity_remap_ = true;
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  // The whole file mapped read-only (Linux; nullptr when mapping failed:
  // then blocks are read into buffer_). When mapped, pos_ and end_ are
  // file offsets into it and the reader never copies.
  char* map_ = nullptr;
  size_t map_bytes_ = 0;
  // Pages before this file offset (page-aligned) have been given back
  // (the rows there are parsed), so that the resident memory of a large
  // log stays that of its samples; the page cache keeps the file.
  size_t released_ = 0;
  bool MapFile(long file_bytes);
  void ReleaseMappedBefore(size_t offset);
  size_t pos_ = 0;  // next unread byte in buffer_ (or map_)
  size_t end_ = 0;  // end of valid bytes in buffer_ (or map_)
  bool eof_ = false;
  size_t bytes_left_ = static_cast<size_t>(-1);  // allowed reads (LimitTo)
  bool at_file_end_ = true;  // this reader's rows end where the file does
  bool part_ = false;        // opened by OpenPart (not at the file start)
  long line_ = 0;
  bool last_line_unterminated_ = false;  // the last line read had no '\n'
  size_t estimated_rows_ = 0;
  char sep_ = ',';
  std::string truncation_warning_;
  // The parts of truncation_warning_, rebuilt by AppendPart with the lines
  // and rows of the part before.
  long truncated_line_ = 0;
  long truncated_fields_ = 0;
  std::string truncated_reason_;
  std::string TruncationWarning(long line, long rows_before) const;

  // Columns (index in the row; -1 absent) and unit factors.
  int n_columns_ = 0;
  int col_time_ = -1, col_sequence_ = -1, col_temperature_ = -1,
      col_status_ = -1;
  int col_gyro_[3] = {-1, -1, -1};
  int col_accel_[3] = {-1, -1, -1};
  std::vector<signed char> role_;  // per column: what it holds
  bool kvh_order_ = false;  // the ten columns of KVH's layout, in its order
  std::vector<std::string> column_names_;
  double time_to_s_ = 1.0;
  double gyro_to_rad_ = 1.0;  // deg or rad -> rad (per s or per sample)
  bool gyro_delta_ = false;
  double accel_to_m_s2_ = 1.0;
  double nominal_rate_hz_ = 0.0;

  ImuLogStatistics stats_{128};
  double last_time_s_ = 0.0;
};

// Reads a whole log; throws InputError. A log with a Time column and at
// least kKvhCsvParallelBytes of rows is parsed in two parts on two threads
// (split at a line end near the middle, joined in order; see
// ReadKvhCsvInParts), with the same samples, statistics and errors as one
// pass.
ImuLog ReadKvhCsv(const std::string& path,
                  const ImuReadOptions& options = ImuReadOptions());

constexpr size_t kKvhCsvParallelBytes = 1u << 20;

// ReadKvhCsv with the split chosen (tests, benchmarks): two parts when the
// log has a Time column and its rows span at least min_parallel_bytes, the
// second part starting at the first line after split_fraction of the rows'
// bytes. A broken row in either part is reported with its line and column
// in the file; a broken time order across the split is reported by reading
// the file again in one pass.
ImuLog ReadKvhCsvInParts(const std::string& path,
                         const ImuReadOptions& options, double split_fraction,
                         size_t min_parallel_bytes);

// For readers of a log in two parts (ReadKvhCsvInParts, azt allan): the
// file offset where the second part begins (the first line start after
// split_fraction of the rows' bytes), or -1 for one part (no Time column,
// fewer than min_parallel_bytes of rows, no line end after the point).
// `opened`: a reader of the file just after Open.
long KvhCsvSplitOffset(const KvhCsvReader& opened, const std::string& path,
                       double split_fraction, size_t min_parallel_bytes);
// Rethrows the error of a second part; an InputError with its line moved
// by the first part's lines (KvhCsvReader::line() at its end).
[[noreturn]] void RethrowPartError(const std::exception_ptr& error,
                                   long lines_before);

}  // namespace azt

#endif  // AZT_IO_KVH_CSV_H_
