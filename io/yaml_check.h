// The one checking layer for azt's YAML files (campaign, calibration and
// scenario files; docs/formats.md "Errors in YAML files"). Every failure is
// an InputError naming the file, the 1-based line and column of the
// offending node (yaml-cpp's marks are 0-based) and what was expected, in
// the same words for the same mistake whatever the file:
//
//   unknown key 'ac_sigma' in tps; valid keys: ac_sigma_mgon
//   unknown key 'sigma_gon' in station TOP: wrong unit, sigma_mgon (mgon)
//     expected; valid keys: orientation_gon, sigma_mgon, ...
//   key 'method' appears twice in processing (first at line 24)
//   missing required key 'hz_gon' in BOTTOM.reference
//   imu.rate_hz: a number expected, got 'fast'
//   imu.rate_hz: a value in (0, inf) Hz expected, got -1
//   YAML syntax error: end of map flow not found
//
// Numbers are read one way everywhere: the whole scalar is a decimal number
// (an optional '+', then what std::from_chars reads), and it is finite.
// yaml-cpp keeps duplicate map keys silently (the first one wins in a
// lookup): CheckKeys and CheckUniqueKeys walk the keys and refuse them.
//
// Read documents through const nodes: yaml-cpp's non-const operator[] adds
// keys, and Node assignment writes through to the tree.
#ifndef AZT_IO_YAML_CHECK_H_
#define AZT_IO_YAML_CHECK_H_

#include <yaml-cpp/yaml.h>

#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace azt {

// The values a number may take, and how a message writes them:
// Range::Closed(0, 400, "gon").HalfOpen() reads "[0, 400) gon".
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  std::string unit;  // appended to the text; "" for none

  static Range Closed(double lo, double hi, std::string unit = "");
  // [lo, hi)
  static Range HalfOpen(double lo, double hi, std::string unit = "");
  // [lo, inf)
  static Range AtLeast(double lo, std::string unit = "");
  // (lo, inf)
  static Range Above(double lo, std::string unit = "");

  bool Contains(double v) const;
  // "[0, 400) gon", "(0, inf) Hz".
  std::string Text() const;
};

// Reads a YAML file; a missing file or a syntax error is an InputError
// ("<kind> does not exist", "YAML syntax error: ..." at line:column).
YAML::Node LoadYamlFile(const std::string& path, const std::string& kind);
// The same for a text already read; file_name is used in the messages.
YAML::Node LoadYamlText(const std::string& text, const std::string& file_name);

// Checks bound to one file. `where` names a mapping ("imu", "a set",
// "BOTTOM.reference"), `what` a value ("imu.rate_hz"); messages start with
// `what`.
class YamlCheck {
 public:
  explicit YamlCheck(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }

  // file:line:col: message (the node's position; file: message when the
  // node has none, e.g. a key that is not there).
  [[noreturn]] void Fail(const YAML::Node& at,
                         const std::string& message) const;
  // file:line: message, for things that have a line but no node.
  [[noreturn]] void FailAtLine(int line, const std::string& message) const;

  // A mapping {key: value, ...}.
  void RequireMap(const YAML::Node& n, const std::string& what) const;
  // Every key of the mapping in `allowed`, none twice; a key with the stem
  // of an allowed key and another unit suffix ("hz_mgon" for "hz_gon") is
  // named as a wrong unit, digits after a number as a decimal comma.
  void CheckKeys(const YAML::Node& map, const std::string& where,
                 const std::vector<std::string>& allowed) const;
  // A mapping whose keys are names (stations): each a non-empty scalar,
  // none twice.
  void CheckUniqueKeys(const YAML::Node& map, const std::string& where) const;
  // map[key]; refuses a missing key.
  YAML::Node Required(const YAML::Node& map, const std::string& key,
                      const std::string& where) const;

  double Number(const YAML::Node& n, const std::string& what) const;
  double NumberIn(const YAML::Node& n, const std::string& what,
                  const Range& range) const;
  // A number, or nullopt for the word given (e.g. 'estimate').
  std::optional<double> NumberOrWord(const YAML::Node& n,
                                     const std::string& what,
                                     const std::string& word) const;
  // A number, or nullopt for null / ~ / an empty value.
  std::optional<double> NumberOrNull(const YAML::Node& n,
                                     const std::string& what) const;
  // A whole number in [lo, hi].
  int Integer(const YAML::Node& n, const std::string& what, int lo,
              int hi) const;
  // true or false (also True/TRUE, False/FALSE).
  bool Bool(const YAML::Node& n, const std::string& what) const;
  // A non-empty scalar.
  std::string String(const YAML::Node& n, const std::string& what) const;
  // A scalar among `choices`: "what: a, b or c expected, got 'x'".
  std::string Choice(const YAML::Node& n, const std::string& what,
                     const std::vector<std::string>& choices) const;
  // [t0, t1] with t1 > t0 (the names in `what`'s messages: t0_s, t1_s).
  std::pair<double, double> Interval(const YAML::Node& n,
                                     const std::string& what) const;

  // null, ~ or an empty value.
  static bool IsNull(const YAML::Node& n);

 private:
  std::string file_;
};

// "site" + "height_m" -> "site.height_m"; an empty `where`: the key.
std::string YamlPath(const std::string& where, const std::string& key);
// The whole of s as a finite decimal number (optional leading '+').
bool ParseYamlNumber(const std::string& s, double* v);

}  // namespace azt

#endif  // AZT_IO_YAML_CHECK_H_
