// Helpers of the command-line tests: run `azt ARGS...` in-process through the
// azt_cli library with its output captured, and match the output against an
// extended regular expression (POSIX regex.h; '.' matches newlines too, as in
// the PASS_REGULAR_EXPRESSION of ctest these checks replaced).
#ifndef AZT_TESTS_APPS_CLI_RUN_H_
#define AZT_TESTS_APPS_CLI_RUN_H_

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <regex.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/azt/cli.h"

namespace azt {
namespace cli {
namespace testing {

struct CliRun {
  int exit_status = -1;
  std::string out;  // the report (stdout of the binary)
  std::string err;  // usage errors, messages, warnings (stderr)
};

// Runs one command; the options are reset to their defaults afterwards (a
// fresh process each time, as for the binary).
inline CliRun RunCli(const std::vector<std::string>& args) {
  gflags::FlagSaver restore_flags_afterwards;
  FLAGS_minloglevel = google::GLOG_ERROR;
  std::ostringstream out, err;
  CliRun r;
  r.exit_status = Run(args, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

// True when `text` contains a match of the extended regular expression.
inline bool ContainsEre(const std::string& text, const std::string& ere) {
  regex_t re;
  if (regcomp(&re, ere.c_str(), REG_EXTENDED | REG_NOSUB) != 0) return false;
  const bool found = regexec(&re, text.c_str(), 0, nullptr, 0) == 0;
  regfree(&re);
  return found;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace testing
}  // namespace cli
}  // namespace azt

#endif  // AZT_TESTS_APPS_CLI_RUN_H_
