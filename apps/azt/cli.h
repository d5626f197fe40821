// The azt command line as a library (target azt_cli): main.cc hands it the
// arguments, the tests in tests/apps/ call it with string streams.
#ifndef AZT_APPS_AZT_CLI_H_
#define AZT_APPS_AZT_CLI_H_

#include <ostream>
#include <string>
#include <vector>

namespace azt {
namespace cli {

// Runs `azt ARGS...` (args without the program name): dispatches to the verb,
// parses its options (unknown options, options of another verb and malformed
// values are usage errors) and returns the exit status of command.h (0 ok,
// 1 bad input, 2 usage error, 3 results written but the model rejected).
// The verb's report goes to `out`, usage errors and messages to `err`.
// Options are gflags: they keep the values of the last call.
int Run(const std::vector<std::string>& args, std::ostream& out,
        std::ostream& err);

}  // namespace cli
}  // namespace azt

#endif  // AZT_APPS_AZT_CLI_H_
