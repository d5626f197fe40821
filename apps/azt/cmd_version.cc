#include "apps/azt/command.h"

namespace azt {
namespace cli {
namespace {

int RunVersion(const std::vector<std::string>& positional,
               const Context& ctx) {
  if (!positional.empty()) throw UsageError{"'version' takes no arguments"};
  ctx.out << "azt 0.1.0\n";
  return kExitOk;
}

}  // namespace

extern const Command kVersionCommand = {
    "version", "version", "print the version", "Prints the azt version.",
    {}, &RunVersion};

}  // namespace cli
}  // namespace azt
