#include "io/yaml_check.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "io/errors.h"
#include "io/text_format.h"

namespace azt {
namespace {

// Unit suffixes of azt's key names (docs/formats.md): a key with another
// one of these than the allowed key is a wrong unit.
const char* const kUnits[] = {"gon",
                              "mgon",
                              "deg",
                              "rad",
                              "mrad",
                              "arcsec",
                              "m",
                              "mm",
                              "km",
                              "s",
                              "ms",
                              "min",
                              "h",
                              "hz",
                              "mg",
                              "g",
                              "ppm",
                              "deg_per_h",
                              "deg_per_h_per_sqrt_hz",
                              "mg_per_sqrt_hz",
                              "deg_s",
                              "rad_s"};

bool IsUnit(const std::string& s) {
  return std::find(std::begin(kUnits), std::end(kUnits), s) != std::end(kUnits);
}

std::string List(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

// A bound as messages write it: 400, 0.5, 1e8, inf.
std::string Bound(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s =
      std::fabs(v) >= 1e6 ? StrPrintf("%g", v) : StrPrintf("%.10g", v);
  const size_t e = s.find("e+");
  if (e != std::string::npos) {
    s.erase(e + 1, 1);  // 1e+08 -> 1e08 -> 1e8
    while (s.size() > e + 2 && s[e + 1] == '0') s.erase(e + 1, 1);
  }
  return s;
}

// The allowed key that `key` would be with another unit suffix (hz_mgon ->
// hz_gon), with its unit; nullopt when there is none.
std::optional<std::pair<std::string, std::string>> OtherUnitOf(
    const std::string& key, const std::vector<std::string>& allowed) {
  for (const std::string& a : allowed) {
    for (const char* u : kUnits) {
      const std::string suffix = std::string("_") + u;
      if (a.size() <= suffix.size() ||
          a.compare(a.size() - suffix.size(), suffix.size(), suffix) != 0) {
        continue;
      }
      const std::string stem = a.substr(0, a.size() - suffix.size() + 1);
      if (key.size() > stem.size() && key.compare(0, stem.size(), stem) == 0 &&
          IsUnit(key.substr(stem.size())) && key.substr(stem.size()) != u) {
        return std::make_pair(a, std::string(u));
      }
    }
  }
  return std::nullopt;
}

// " (a decimal comma: azt reads a decimal point, write 37.12345)" when s is
// a number with a decimal comma; " (the unit is in the key's name: write
// the number alone)" when s is a number and a word; else "".
std::string NumberHint(const std::string& s) {
  const size_t comma = s.find(',');
  if (comma != std::string::npos) {
    std::string dotted = s;
    dotted[comma] = '.';
    double v = 0.0;
    if (ParseYamlNumber(dotted, &v)) {
      return " (a decimal comma: azt reads a decimal point, write " + dotted +
             ")";
    }
    return "";
  }
  size_t end = s.size();
  while (end > 0 && std::isalpha(static_cast<unsigned char>(s[end - 1]))) --end;
  size_t num_end = end;
  while (num_end > 0 && s[num_end - 1] == ' ') --num_end;
  double v = 0.0;
  if (end < s.size() && num_end > 0 &&
      ParseYamlNumber(s.substr(0, num_end), &v))
    return " (the unit is in the key's name: write the number alone)";
  return "";
}

std::string Got(const YAML::Node& n) {
  if (!n) return "nothing";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  if (YamlCheck::IsNull(n)) return "an empty value";
  return "'" + n.Scalar() + "'";
}

}  // namespace

Range Range::Closed(double lo, double hi, std::string unit) {
  return Range{lo, hi, false, false, std::move(unit)};
}
Range Range::HalfOpen(double lo, double hi, std::string unit) {
  return Range{lo, hi, false, true, std::move(unit)};
}
Range Range::AtLeast(double lo, std::string unit) {
  return Range{lo, std::numeric_limits<double>::infinity(), false, true,
               std::move(unit)};
}
Range Range::Above(double lo, std::string unit) {
  return Range{lo, std::numeric_limits<double>::infinity(), true, true,
               std::move(unit)};
}

bool Range::Contains(double v) const {
  return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string Range::Text() const {
  std::string t = std::string(lo_open ? "(" : "[") + Bound(lo) + ", " +
                  Bound(hi) + (hi_open ? ")" : "]");
  return unit.empty() ? t : t + " " + unit;
}

bool ParseYamlNumber(const std::string& s, double* v) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b < e && *b == '+') {
    ++b;
    if (b < e && *b == '-') return false;  // "+-1"
  }
  const auto r = std::from_chars(b, e, *v);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(*v);
}

std::string YamlPath(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
}

YAML::Node LoadYamlFile(const std::string& path, const std::string& kind) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, 0, kind + " does not exist");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw InputError(path, e.mark.line + 1, "YAML syntax error: " + e.msg,
                     e.mark.column + 1);
  } catch (const YAML::Exception& e) {
    throw InputError(path, 0, std::string("cannot read YAML: ") + e.what());
  }
}

YAML::Node LoadYamlText(const std::string& text, const std::string& file_name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file_name, e.mark.line + 1, "YAML syntax error: " + e.msg,
                     e.mark.column + 1);
  } catch (const YAML::Exception& e) {
    throw InputError(file_name, 0,
                     std::string("cannot read YAML: ") + e.what());
  }
}

void YamlCheck::Fail(const YAML::Node& at, const std::string& message) const {
  if (!at) throw InputError(file_, 0, message);
  const YAML::Mark m = at.Mark();
  if (m.is_null()) throw InputError(file_, 0, message);
  throw InputError(file_, m.line + 1, message, m.column + 1);
}

void YamlCheck::FailAtLine(int line, const std::string& message) const {
  throw InputError(file_, line, message);
}

void YamlCheck::RequireMap(const YAML::Node& n, const std::string& what) const {
  if (!n.IsMap()) Fail(n, what + ": a mapping {key: value, ...} expected");
}

void YamlCheck::CheckUniqueKeys(const YAML::Node& map,
                                const std::string& where) const {
  RequireMap(map, where);
  std::map<std::string, int> first_line;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar() || it->first.Scalar().empty())
      Fail(it->first,
           where + ": a name (a plain key) expected, got " + Got(it->first));
    const std::string key = it->first.Scalar();
    const int line = it->first.Mark().line + 1;
    const auto [at, inserted] = first_line.emplace(key, line);
    if (!inserted) {
      Fail(it->first, "key '" + key + "' appears twice in " + where +
                          " (first at line " + std::to_string(at->second) +
                          ")");
    }
  }
}

void YamlCheck::CheckKeys(const YAML::Node& map, const std::string& where,
                          const std::vector<std::string>& allowed) const {
  CheckUniqueKeys(map, where);
  std::string previous_key, previous_number;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.Scalar();
    const bool known =
        std::find(allowed.begin(), allowed.end(), key) != allowed.end();
    const bool digits =
        key.find_first_not_of("0123456789") == std::string::npos;
    if (!known && digits && IsNull(it->second) && !previous_number.empty()) {
      Fail(it->first, "a decimal comma? '" + previous_key + ": " +
                          previous_number + "," + key +
                          "' reads as two entries, " + previous_key + ": " +
                          previous_number + " and '" + key +
                          "'; azt reads a decimal point: write " +
                          previous_key + ": " + previous_number + "." + key);
    }
    if (!known) {
      const auto other = OtherUnitOf(key, allowed);
      std::string hint;
      if (other && !map[other->first]) {
        hint = ": wrong unit, " + other->first + " (" + other->second +
               ") expected";
      }
      Fail(it->first, "unknown key '" + key + "' in " + where + hint +
                          "; valid keys: " + List(allowed));
    }
    previous_key = key;
    previous_number.clear();
    double v = 0.0;
    if (it->second.IsScalar() && ParseYamlNumber(it->second.Scalar(), &v))
      previous_number = it->second.Scalar();
  }
}

YAML::Node YamlCheck::Required(const YAML::Node& map, const std::string& key,
                               const std::string& where) const {
  const YAML::Node n = map[key];
  if (!n) Fail(map, "missing required key '" + key + "' in " + where);
  return n;
}

bool YamlCheck::IsNull(const YAML::Node& n) {
  return n.IsNull() || (n.IsScalar() && n.Tag() != "!" &&
                        (n.Scalar() == "null" || n.Scalar() == "~" ||
                         n.Scalar() == "Null" || n.Scalar() == "NULL"));
}

double YamlCheck::Number(const YAML::Node& n, const std::string& what) const {
  double v = 0.0;
  if (!n.IsScalar() || !ParseYamlNumber(n.Scalar(), &v)) {
    Fail(n, what + ": a number expected, got " + Got(n) +
                (n.IsScalar() ? NumberHint(n.Scalar()) : ""));
  }
  return v;
}

double YamlCheck::NumberIn(const YAML::Node& n, const std::string& what,
                           const Range& range) const {
  const double v = Number(n, what);
  if (!range.Contains(v)) {
    Fail(n, what + ": a value in " + range.Text() + " expected, got " +
                n.Scalar());
  }
  return v;
}

std::optional<double> YamlCheck::NumberOrWord(const YAML::Node& n,
                                              const std::string& what,
                                              const std::string& word) const {
  if (n.IsScalar() && n.Scalar() == word) return std::nullopt;
  double v = 0.0;
  if (!n.IsScalar() || !ParseYamlNumber(n.Scalar(), &v)) {
    Fail(n, what + ": a number or '" + word + "' expected, got " + Got(n) +
                (n.IsScalar() ? NumberHint(n.Scalar()) : ""));
  }
  return v;
}

std::optional<double> YamlCheck::NumberOrNull(const YAML::Node& n,
                                              const std::string& what) const {
  if (IsNull(n)) return std::nullopt;
  double v = 0.0;
  if (!n.IsScalar() || !ParseYamlNumber(n.Scalar(), &v)) {
    Fail(n, what + ": a number or null expected, got " + Got(n) +
                (n.IsScalar() ? NumberHint(n.Scalar()) : ""));
  }
  return v;
}

int YamlCheck::Integer(const YAML::Node& n, const std::string& what, int lo,
                       int hi) const {
  const double v = Number(n, what);
  if (v != std::floor(v)) {
    Fail(n, what + ": a whole number expected, got " + n.Scalar());
  }
  if (!(v >= lo && v <= hi)) {
    Fail(n, what + ": a value in " + Range::Closed(lo, hi).Text() +
                " expected, got " + n.Scalar());
  }
  return static_cast<int>(v);
}

bool YamlCheck::Bool(const YAML::Node& n, const std::string& what) const {
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  Fail(n, what + ": true or false expected, got " + Got(n));
}

std::string YamlCheck::String(const YAML::Node& n,
                              const std::string& what) const {
  if (!n.IsScalar() || n.Scalar().empty())
    Fail(n, what + ": a non-empty string expected, got " + Got(n));
  return n.Scalar();
}

std::string YamlCheck::Choice(const YAML::Node& n, const std::string& what,
                              const std::vector<std::string>& choices) const {
  std::string list;
  for (size_t i = 0; i < choices.size(); ++i) {
    list += (i == 0                    ? ""
             : i + 1 == choices.size() ? " or "
                                       : ", ") +
            choices[i];
  }
  if (n.IsScalar() &&
      std::find(choices.begin(), choices.end(), n.Scalar()) != choices.end()) {
    return n.Scalar();
  }
  Fail(n, what + ": " + list + " expected, got " + Got(n));
}

std::pair<double, double> YamlCheck::Interval(const YAML::Node& n,
                                              const std::string& what) const {
  if (!n.IsSequence() || n.size() != 2)
    Fail(n, what + ": [t0_s, t1_s] expected, got " + Got(n));
  const double t0 = Number(n[0], what + " t0_s");
  const double t1 = Number(n[1], what + " t1_s");
  if (!(t1 > t0)) Fail(n, what + ": t1_s must be after t0_s");
  return {t0, t1};
}

}  // namespace azt
