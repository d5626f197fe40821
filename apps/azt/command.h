// The azt command line: one Command per verb (cmd_<verb>.cc), registered in
// commands.cc and run by cli.cc. A command gets its positional arguments; its options are gflags
// defined in its own file and listed in Command::flags, so that cli.cc can
// refuse options that do not belong to the verb (usage error, exit 2).
#ifndef AZT_APPS_AZT_COMMAND_H_
#define AZT_APPS_AZT_COMMAND_H_

#include <ostream>
#include <string>
#include <vector>

namespace azt {
namespace cli {

// Exit status, docs/results.md.
constexpr int kExitOk = 0;
constexpr int kExitBadInput = 1;
constexpr int kExitUsage = 2;
// The results were computed and are all written, but a model test rejected
// them (ProcessResult::ModelRejected): report.txt and result.json say so in
// their status. Exit 1 and 2 write nothing.
constexpr int kExitModelRejected = 3;

// Thrown by a command for a usage error (wrong number of arguments, an
// option value out of range); cli.cc prints it with the usage line, exit 2.
struct UsageError {
  std::string message;
};

// Where a command prints: its report to `out`, warnings and notes to `err`
// (std::cout and std::cerr in the binary, string streams in the tests).
struct Context {
  std::ostream& out;
  std::ostream& err;
};

struct Command {
  const char* name;
  const char* synopsis;  // "inspect FILE [--json F]"
  const char* summary;   // one line
  const char* help;      // a paragraph: what it does, what it writes
  std::vector<std::string> flags;  // gflags names the verb accepts
  int (*run)(const std::vector<std::string>& positional, const Context& ctx);
};

// True when stderr is a terminal (progress bars only then).
bool StderrIsTerminal();

// The command line as typed ("azt process c.yaml --out r"), arguments with
// spaces or quotes shell-quoted; set by main() before the verb runs (empty
// in the tests).
const std::string& InvocationLine();
void SetInvocation(int argc, char** argv);

// The current time in UTC, ISO 8601 to the second ("2026-12-15T21:30:05Z").
std::string UtcNowIso8601();

}  // namespace cli
}  // namespace azt

#endif  // AZT_APPS_AZT_COMMAND_H_
