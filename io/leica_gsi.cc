#include "io/leica_gsi.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>

#include "io/errors.h"
#include "io/file_kind.h"
#include "io/tps_text.h"
#include "models/angle.h"

namespace azt {
namespace {

struct Word {
  int wi = 0;
  char unit = ' ';
  bool negative = false;
  std::string data;
  int column = 0;  // 1-based position of the word in the line
};

// Angle of a word in gon. Unit codes: see leica_gsi.h.
bool AngleGon(const Word& w, std::uint64_t d, double* gon, std::string* error) {
  double value = 0.0;
  switch (w.unit) {
    case '2':
      value = static_cast<double>(d) * 1e-5;
      break;
    case '3':
      value = DegToGon(static_cast<double>(d) * 1e-5);
      break;
    case '4': {
      // ddd.mmsss: degrees, minutes, seconds with one decimal.
      const std::uint64_t deg = d / 100000;
      const std::uint64_t min = (d / 1000) % 100;
      const double sec = static_cast<double>(d % 1000) * 0.1;
      if (min >= 60 || sec >= 60.0) {
        *error = "degrees-minutes-seconds value '" + w.data +
                 "' has minutes or seconds of 60 or more";
        return false;
      }
      value = DegToGon(static_cast<double>(deg) +
                       static_cast<double>(min) / 60.0 + sec / 3600.0);
      break;
    }
    case '5':
      value = static_cast<double>(d) * 1e-4 * (400.0 / 6400.0);
      break;
    default:
      *error = std::string("angle unit code '") + w.unit +
               "' at position 6; expected 2 (gon), 3 (decimal degrees), 4 "
               "(DMS) or 5 (mil)";
      return false;
  }
  *gon = w.negative ? -value : value;
  return true;
}

bool DigitsValue(const std::string& s, std::uint64_t* v) {
  if (s.empty()) return false;
  std::uint64_t x = 0;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    x = x * 10 + static_cast<unsigned>(c - '0');
  }
  *v = x;
  return true;
}

// The words of one GSI block (a line without its trailing blanks): GSI-8
// or GSI-16 (a leading '*'), blank-separated, each WI (2 or 3 digits),
// unit, sign and data. Throws with the column of a malformed word.
std::vector<Word> SplitWords(const std::string& line, const std::string& path,
                             int number) {
  const bool gsi16 = line[0] == '*';
  const size_t n = gsi16 ? 16 : 8;
  const size_t word_len = 7 + n;
  size_t i = gsi16 ? 1 : 0;
  std::vector<Word> words;
  while (i < line.size()) {
    if (line[i] == ' ') {
      ++i;
      continue;
    }
    const int column = static_cast<int>(i) + 1;
    if (line.size() - i < word_len) {
      throw InputError(path, number,
                       std::string("word of ") + std::to_string(word_len) +
                           " characters expected (" +
                           (gsi16 ? "GSI-16" : "GSI-8") + "), only " +
                           std::to_string(line.size() - i) + " left",
                       column);
    }
    const std::string text = line.substr(i, word_len);
    if (!std::isdigit(static_cast<unsigned char>(text[0])) ||
        !std::isdigit(static_cast<unsigned char>(text[1]))) {
      throw InputError(
          path, number,
          "word index (2 digits) expected at the start of word '" + text + "'",
          column);
    }
    Word w;
    w.column = column;
    w.wi = (text[0] - '0') * 10 + (text[1] - '0');
    if (w.wi == 56 && std::isdigit(static_cast<unsigned char>(text[2]))) {
      w.wi = w.wi * 10 + (text[2] - '0');  // three-digit WI 560-569
    }
    w.unit = text[5];
    if (text[6] != '+' && text[6] != '-') {
      throw InputError(
          path, number,
          "sign (+ or -) expected at position 7 of word '" + text + "'",
          column + 6);
    }
    w.negative = text[6] == '-';
    w.data = text.substr(7);
    words.push_back(w);
    i += word_len;
    if (i < line.size() && line[i] != ' ') {
      throw InputError(path, number,
                       "blank expected after the word '" + text + "'",
                       static_cast<int>(i) + 1);
    }
  }
  return words;
}

// Midnight: WI 560 is the time of day, so a reading after midnight reads
// less than the one before it. Readings are stored in the order taken;
// a time more than 12 h before the previous one is taken as the next day
// (a set lasts hours, not 12 h, and clocks are not set back by 12 h).
struct DayRollover {
  static constexpr double kDayS = 86400.0;
  static constexpr double kRolloverS = 43200.0;
  double day_offset_s = 0.0;
  double previous_time_s = -1.0;

  // The time of day as time since the first day's midnight.
  double Continue(double time_of_day_s) {
    if (previous_time_s >= 0.0 &&
        time_of_day_s + day_offset_s < previous_time_s - kRolloverS) {
      day_offset_s += kDayS;
    }
    previous_time_s = time_of_day_s + day_offset_s;
    return previous_time_s;
  }
};

// What one block says: Hz (WI 21), V (WI 22), the time (WI 560); WI 31 is
// checked for its unit. Throws with the column of a bad value.
struct BlockValues {
  bool has_hz = false, has_v = false, has_time = false;
  double hz_gon = 0.0, v_gon = 100.0, time_s = 0.0;
  int hz_column = 1, v_column = 1;
};

BlockValues ReadBlockValues(const std::vector<Word>& words,
                            const std::string& path, int number,
                            DayRollover* days) {
  BlockValues b;
  for (const Word& w : words) {
    if (w.wi != 21 && w.wi != 22 && w.wi != 31 && w.wi != 560) continue;
    std::uint64_t d = 0;
    if (!DigitsValue(w.data, &d)) {
      throw InputError(path, number,
                       "WI " + std::to_string(w.wi) +
                           ": digits expected, got '" + w.data + "'",
                       w.column + 7);
    }
    std::string error;
    if (w.wi == 21 || w.wi == 22) {
      double gon = 0.0;
      if (!AngleGon(w, d, &gon, &error)) {
        throw InputError(path, number,
                         "WI " + std::to_string(w.wi) + ": " + error,
                         w.column + 5);
      }
      if (w.wi == 21) {
        b.has_hz = true;
        b.hz_gon = gon;
        b.hz_column = w.column;
      } else {
        b.has_v = true;
        b.v_gon = gon;
        b.v_column = w.column;
      }
    } else if (w.wi == 31) {
      if (w.unit != '0' && w.unit != '6' && w.unit != '8') {
        throw InputError(path, number,
                         std::string("WI 31 (slope distance): unit code '") +
                             w.unit +
                             "' at position 6; expected 0, 6 or 8 (metres)",
                         w.column + 5);
      }
    } else {  // 560: time hhmmss
      const std::uint64_t hh = d / 10000, mm = (d / 100) % 100, ss = d % 100;
      if (hh >= 24 || mm >= 60 || ss >= 60) {
        throw InputError(
            path, number,
            "WI 560 (time hhmmss): a time of day expected, got '" + w.data +
                "'",
            w.column + 7);
      }
      b.has_time = true;
      b.time_s = days->Continue(static_cast<double>(hh * 3600 + mm * 60 + ss));
    }
  }
  return b;
}

// The campaign's `periods` of the file, one 1-based static period per
// reading, and the check that every excluded line exists.
void ApplyOptions(const std::string& path, const GsiReadOptions& options,
                  int lines, std::vector<TpsReading>* readings) {
  if (!options.skip_lines.empty() && *options.skip_lines.rbegin() > lines) {
    throw InputError(path, *options.skip_lines.rbegin(),
                     "the campaign excludes this line, but the file has only " +
                         std::to_string(lines) + " lines");
  }
  if (options.periods.empty()) return;
  if (options.periods.size() != readings->size()) {
    throw InputError(
        path, 0,
        "the campaign gives " + std::to_string(options.periods.size()) +
            " periods but the file holds " + std::to_string(readings->size()) +
            " readings; one 1-based static period per reading expected");
  }
  for (size_t k = 0; k < readings->size(); ++k) {
    if (options.periods[k] < 1) {
      throw InputError(path, (*readings)[k].source_line,
                       "period " + std::to_string(options.periods[k]) +
                           " for this reading; periods are 1-based");
    }
    (*readings)[k].period = options.periods[k];
  }
}

}  // namespace

std::vector<TpsReading> ReadLeicaGsi(const std::string& path,
                                     const GsiReadOptions& options) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open");
  std::vector<TpsReading> readings;
  std::string line;
  int number = 0;
  DayRollover days;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1) StripUtf8Bom(&line);
    if (options.skip_lines.count(number) > 0) {
      if (line.find_first_not_of(" \t\r") == std::string::npos ||
          line[0] == '#') {
        throw InputError(path, number,
                         "the campaign excludes this line, but it holds no "
                         "GSI block (blank or a comment)");
      }
      continue;
    }
    if (!line.empty() && line[0] == '#') continue;  // a comment line
    while (!line.empty() &&
           std::isspace(static_cast<unsigned char>(line.back()))) {
      line.pop_back();
    }
    if (line.empty()) continue;
    const std::vector<Word> words = SplitWords(line, path, number);
    const BlockValues b = ReadBlockValues(words, path, number, &days);
    if (!b.has_hz) continue;  // not a reading (a station or code block)
    TpsReading r;
    r.station = options.station;
    r.source_file = path;
    r.source_line = number;
    r.time_s = b.has_time ? b.time_s : std::numeric_limits<double>::quiet_NaN();
    const int face = b.has_v && b.v_gon > 200.0 ? 2 : 1;
    std::string error;
    if (!ReduceToFaceOne(b.hz_gon, b.v_gon, face, &r, &error)) {
      throw InputError(path, number, error,
                       error.rfind("Hz", 0) == 0 ? b.hz_column : b.v_column);
    }
    readings.push_back(std::move(r));
  }
  ApplyOptions(path, options, number, &readings);
  return readings;
}

}  // namespace azt
