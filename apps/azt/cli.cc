// The azt command line as a library: dispatch to the verbs of commands.cc,
// the help texts, option parsing and the exit status (main.cc only calls Run).
#include "apps/azt/cli.h"

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "apps/azt/command.h"
#include "apps/azt/commands.h"
#include "io/gnuplot.h"

DEFINE_bool(verbose, false, "Log progress and details to stderr");

namespace azt {
namespace cli {

bool StderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

namespace {
std::string& Invocation() {
  static std::string line;
  return line;
}
}  // namespace

const std::string& InvocationLine() { return Invocation(); }

void SetInvocation(int argc, char** argv) {
  std::string line = "azt";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool plain =
        !a.empty() && a.find_first_of(" \t'\"\\$`!*?;&|<>()") == std::string::npos;
    line += " " + (plain ? a : ShellQuote(a));
  }
  Invocation() = line;
}

std::string UtcNowIso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm_utc{};
  gmtime_r(&now, &tm_utc);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm_utc);
  return buf;
}

namespace {

void PrintOverview(std::ostream& out) {
  out << "azt - IMU-based high-precision azimuth transfer\n\n"
      << "usage: azt COMMAND [ARGS] [OPTIONS]\n\ncommands:\n";
  for (const Command& c : AllCommands()) {
    std::string name = c.name;
    name.resize(std::max<size_t>(name.size() + 2, 12), ' ');
    out << "  " << name << c.summary << "\n";
  }
  out << "\n'azt help COMMAND' shows one command. Global options: -v, "
         "--verbose.\n"
         "Exit status: 0 success; 1 bad input (the message names file, line\n"
         "and what was expected; nothing is written); 2 usage error (nothing\n"
         "is written); 3 results written, model rejected: a model test of\n"
         "'process' failed (rotation inside a rest, a gross error left after\n"
         "data snooping, an inconsistent set, a failed plausibility check);\n"
         "every output is written and marked rejected in its status.\n";
}

const Command* FindCommand(const std::string& name) {
  for (const Command& c : AllCommands()) {
    if (name == c.name) return &c;
  }
  return nullptr;
}

void PrintCommandHelp(const Command& c, std::ostream& out) {
  out << "usage: azt " << c.synopsis << "\n\n" << c.help << "\n";
  if (!c.flags.empty()) {
    out << "\noptions:\n";
    for (const std::string& f : c.flags) {
      gflags::CommandLineFlagInfo info;
      if (gflags::GetCommandLineFlagInfo(f.c_str(), &info)) {
        // Doubles as the shortest text that reads back (0.05, not
        // 0.050000000000000003).
        std::string default_text = info.default_value;
        if (info.type == "double") {
          char* end = nullptr;
          const double v = std::strtod(default_text.c_str(), &end);
          if (end != default_text.c_str() && *end == '\0') {
            char buf[32];
            for (int digits = 1; digits <= 17; ++digits) {
              std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
              if (std::strtod(buf, nullptr) == v) break;
            }
            default_text = buf;
          }
        }
        out << "  --" << info.name << " (" << info.type << ", default '"
            << default_text << "')\n      " << info.description << "\n";
      }
    }
  }
}

int Usage(const Command* c, const std::string& message, std::ostream& err) {
  err << "azt: " << message << "\n";
  if (c != nullptr) {
    err << "usage: azt " << c->synopsis << "\n";
  } else {
    err << "usage: azt COMMAND [ARGS] [OPTIONS]; see 'azt --help'\n";
  }
  return kExitUsage;
}

// Parses the options of one verb with gflags' own value checking; unknown
// options, options of another verb and malformed values are usage errors.
bool ParseOptions(const Command& c, const std::vector<std::string>& args,
                  std::vector<std::string>* positional, std::string* error) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--") {
      positional->insert(positional->end(), args.begin() + i + 1, args.end());
      return true;
    }
    if (a.size() < 2 || a[0] != '-') {
      positional->push_back(a);
      continue;
    }
    if (a == "-v" || a == "--verbose") {
      FLAGS_verbose = true;
      continue;
    }
    std::string body = a.substr(a[1] == '-' ? 2 : 1);
    std::string name = body, value;
    bool has_value = false;
    const size_t eq = body.find('=');
    if (eq != std::string::npos) {
      name = body.substr(0, eq);
      value = body.substr(eq + 1);
      has_value = true;
    }
    gflags::CommandLineFlagInfo info;
    bool known = std::find(c.flags.begin(), c.flags.end(), name) != c.flags.end();
    bool negated = false;
    if (!known && name.rfind("no", 0) == 0 &&
        std::find(c.flags.begin(), c.flags.end(), name.substr(2)) !=
            c.flags.end()) {
      name = name.substr(2);
      negated = true;
      known = true;
    }
    if (!known || !gflags::GetCommandLineFlagInfo(name.c_str(), &info)) {
      *error = "unknown option '" + a + "' for 'azt " + c.name + "'";
      return false;
    }
    if (info.type == "bool") {
      if (!has_value) value = negated ? "false" : "true";
    } else if (!has_value) {
      if (i + 1 >= args.size()) {
        *error = "option --" + name + " needs a value";
        return false;
      }
      value = args[++i];
    }
    if (gflags::SetCommandLineOption(name.c_str(), value.c_str()).empty()) {
      *error = "invalid value '" + value + "' for option --" + name + " (" +
               info.type + " expected)";
      return false;
    }
  }
  return true;
}

}  // namespace

int Run(const std::vector<std::string>& args, std::ostream& out,
        std::ostream& err) {
  if (args.empty()) return Usage(nullptr, "no command given", err);
  const std::string verb = args[0];
  if (verb == "--help" || verb == "-h" || verb == "help") {
    if (verb == "help" && args.size() > 1) {
      const Command* c = FindCommand(args[1]);
      if (c == nullptr) {
        return Usage(nullptr, "unknown command '" + args[1] + "'", err);
      }
      PrintCommandHelp(*c, out);
      return kExitOk;
    }
    PrintOverview(out);
    return kExitOk;
  }
  if (verb == "--version") {
    out << "azt 0.1.0\n";
    return kExitOk;
  }
  const Command* c = FindCommand(verb);
  if (c == nullptr) return Usage(nullptr, "unknown command '" + verb + "'", err);
  std::vector<std::string> rest(args.begin() + 1, args.end());
  if (std::find(rest.begin(), rest.end(), "--help") != rest.end() ||
      std::find(rest.begin(), rest.end(), "-h") != rest.end()) {
    PrintCommandHelp(*c, out);
    return kExitOk;
  }
  std::vector<std::string> positional;
  std::string error;
  if (!ParseOptions(*c, rest, &positional, &error)) return Usage(c, error, err);
  if (FLAGS_verbose) FLAGS_minloglevel = google::GLOG_INFO;
  const Context ctx{out, err};
  try {
    return c->run(positional, ctx);
  } catch (const UsageError& e) {
    return Usage(c, e.message, err);
  } catch (const std::exception& e) {
    // InputError (io/errors.h) and every other failure: bad input, exit 1.
    err << "azt " << c->name << ": error: " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace cli
}  // namespace azt
