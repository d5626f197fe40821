// Registry of the azt verbs; each is defined in its cmd_<verb>.cc.
#ifndef AZT_APPS_AZT_COMMANDS_H_
#define AZT_APPS_AZT_COMMANDS_H_

#include <vector>

#include "apps/azt/command.h"

namespace azt {
namespace cli {

const std::vector<Command>& AllCommands();

}  // namespace cli
}  // namespace azt

#endif  // AZT_APPS_AZT_COMMANDS_H_
