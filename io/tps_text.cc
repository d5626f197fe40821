#include "io/tps_text.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "io/errors.h"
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

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

}  // namespace

bool ReduceToFaceOne(double hz_gon, double v_gon, int face, TpsReading* r,
                     std::string* error) {
  if (!(hz_gon >= 0.0 && hz_gon < 400.0)) {
    *error = "Hz " + Format("%.6f", hz_gon) + " gon outside [0, 400) gon";
    return false;
  }
  if (!(v_gon > 0.0 && v_gon < 400.0)) {
    *error = "V " + Format("%.6f", v_gon) + " gon outside (0, 400) gon";
    return false;
  }
  if (face != 1 && face != 2) {
    *error = "face " + std::to_string(face) + ": 1 or 2 expected";
    return false;
  }
  if ((face == 1 && v_gon > 200.0) || (face == 2 && v_gon < 200.0)) {
    *error = "face " + std::to_string(face) + " contradicts V " +
             Format("%.6f", v_gon) +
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

std::vector<TpsReading> ReadTpsText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open");
  std::vector<TpsReading> readings;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    const std::vector<Field> f = Split(line);
    if (f.empty()) continue;
    if (f.size() < 3 || f.size() > 5) {
      throw InputError(path, number,
                       std::to_string(f.size()) +
                           " fields; expected 3 to 5: station time_s hz_gon "
                           "[v_gon [face]]",
                       f.size() > 5 ? f[5].column : 1);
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
            std::string(what) + ": a number expected, got '" + f[i].text + "'",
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
  return readings;
}

}  // namespace azt
