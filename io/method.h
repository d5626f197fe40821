// The processing methods, named as campaign files and the command line name
// them (docs/campaign.md "processing", docs/commands.md "process").
#ifndef AZT_IO_METHOD_H_
#define AZT_IO_METHOD_H_

#include <string>

namespace azt {

// euler1d and euler3d: the paper's Euler integration, per set; batch: the
// joint Ceres adjustment of all sets.
enum class Method { kEuler1d, kEuler3d, kBatch };

// "euler1d", "euler3d", "batch".
const char* MethodName(Method method);
// Parses a method name; false when unknown.
bool ParseMethod(const std::string& name, Method* method);

}  // namespace azt

#endif  // AZT_IO_METHOD_H_
