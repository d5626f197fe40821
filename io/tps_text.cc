#include "io/tps_text.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "io/errors.h"
#include "io/file_kind.h"
#include "io/text_format.h"
#include "models/angle.h"

namespace azt {
namespace {

struct Field {
  std::string text;
  int column = 0;  // 1-based character column
};

std::vector<Field> Split(const std::string& line) {
  std::vector<Field> fields;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])))
      ++i;
    if (i >= line.size()) break;
    const size_t start = i;
    while (i < line.size() &&
           !std::isspace(static_cast<unsigned char>(line[i])))
      ++i;
    fields.push_back(
        {line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return fields;
}

bool ParseFinite(const std::string& s, double* v) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b < e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, *v);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(*v);
}

// What a field that is not a number probably is, for the message: a
// decimal comma ("62,56123"), a letter among digits ("309.19O629").
std::string NumberHint(const std::string& s) {
  const size_t comma = s.find(',');
  if (comma != std::string::npos) {
    std::string dotted = s;
    dotted[comma] = '.';
    double v = 0.0;
    if (dotted.find(',') == std::string::npos && ParseFinite(dotted, &v)) {
      return " (a decimal comma: azt reads a decimal point, " + dotted + ")";
    }
    return " (commas do not separate fields: use blanks)";
  }
  for (size_t k = 0; k < s.size(); ++k) {
    const char c = s[k];
    if (std::isalpha(static_cast<unsigned char>(c)) && c != 'e' && c != 'E' &&
        k > 0) {
      return std::string(" (the character '") + c + "' at position " +
             std::to_string(k + 1) + " of it is not a digit)";
    }
  }
  return "";
}

}  // namespace

bool ReduceToFaceOne(double hz_gon, double v_gon, int face, TpsReading* r,
                     std::string* error) {
  if (!(hz_gon >= 0.0 && hz_gon < 400.0)) {
    *error = "Hz " + StrPrintf("%.6f", hz_gon) + " gon outside [0, 400) gon";
    return false;
  }
  if (!(v_gon > 0.0 && v_gon < 400.0)) {
    *error = "V " + StrPrintf("%.6f", v_gon) + " gon outside (0, 400) gon";
    return false;
  }
  if (face != 1 && face != 2) {
    *error = "face " + std::to_string(face) + ": 1 or 2 expected";
    return false;
  }
  if ((face == 1 && v_gon > 200.0) || (face == 2 && v_gon < 200.0)) {
    *error = "face " + std::to_string(face) + " contradicts V " +
             StrPrintf("%.6f", v_gon) +
             " gon (face I has V < 200 gon, face II V > 200 gon)";
    return false;
  }
  r->face = face;
  if (face == 2) {
    r->hz_rad = GonToRad(WrapGon0To400(hz_gon - 200.0));
    r->v_rad = GonToRad(400.0 - v_gon);
  } else {
    r->hz_rad = GonToRad(hz_gon);
    r->v_rad = GonToRad(v_gon);
  }
  return true;
}

std::vector<TpsReading> ReadTpsText(const std::string& path,
                                    const std::set<int>& skip_lines) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open");
  std::vector<TpsReading> readings;
  std::string line;
  int number = 0;
  bool first_content = true;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1) StripUtf8Bom(&line);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    const std::vector<Field> f = Split(line);
    if (skip_lines.count(number) > 0) {
      if (f.empty()) {
        throw InputError(path, number,
                         "the campaign excludes this line, but it holds no "
                         "reading (blank or a comment)");
      }
      first_content = false;
      continue;
    }
    if (f.empty()) continue;
    const bool first = first_content;
    first_content = false;
    if (f.size() == 1 || (f.size() == 2 && line.find_first_of(",;") !=
                                               std::string::npos)) {
      const size_t sep = line.find_first_of(",;");
      if (sep != std::string::npos) {
        throw InputError(path, number,
                         std::string("fields separated by '") + line[sep] +
                             "'; TPS text separates station time_s hz_gon "
                             "[v_gon [face]] by blanks",
                         static_cast<int>(sep) + 1);
      }
    }
    if (f.size() < 3 || f.size() > 5) {
      throw InputError(path, number,
                       std::to_string(f.size()) +
                           " fields; expected 3 to 5: station time_s hz_gon "
                           "[v_gon [face]]",
                       f.size() > 5 ? f[5].column : 1);
    }
    double probe = 0.0;
    if (first && !ParseFinite(f[1].text, &probe) &&
        !ParseFinite(f[2].text, &probe) &&
        f[1].text.find_first_of("0123456789") == std::string::npos) {
      throw InputError(path, number,
                       "a header line? time_s: a number expected, got '" +
                           f[1].text +
                           "'; start a header or any comment with '#'",
                       f[1].column);
    }
    TpsReading r;
    r.station = f[0].text;
    r.source_file = path;
    r.source_line = number;
    double hz_gon = 0.0, v_gon = 100.0;
    auto number_at = [&](size_t i, const char* what, double* v) {
      if (!ParseFinite(f[i].text, v)) {
        throw InputError(
            path, number,
            std::string(what) + ": a number expected, got '" + f[i].text +
                "'" + NumberHint(f[i].text),
            f[i].column);
      }
    };
    number_at(1, "time_s", &r.time_s);
    number_at(2, "hz_gon", &hz_gon);
    if (f.size() > 3) number_at(3, "v_gon", &v_gon);
    int face = 1;
    if (f.size() > 4) {
      if (f[4].text != "1" && f[4].text != "2") {
        throw InputError(path, number,
                         "face: 1 or 2 expected, got '" + f[4].text + "'",
                         f[4].column);
      }
      face = f[4].text[0] - '0';
    }
    std::string error;
    if (!ReduceToFaceOne(hz_gon, v_gon, face, &r, &error)) {
      const bool about_v = error.rfind("V ", 0) == 0 ||
                           error.find("contradicts") != std::string::npos;
      const int column = error.rfind("Hz", 0) == 0 ? f[2].column
                         : about_v && f.size() > 3 ? f[3].column
                                                   : f[0].column;
      throw InputError(path, number, error, column);
    }
    readings.push_back(std::move(r));
  }
  if (in.bad()) throw InputError(path, 0, "read error");
  if (!skip_lines.empty() && *skip_lines.rbegin() > number) {
    throw InputError(path, *skip_lines.rbegin(),
                     "the campaign excludes this line, but the file has only " +
                         std::to_string(number) + " lines");
  }
  return readings;
}

}  // namespace azt
