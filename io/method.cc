#include "io/method.h"

namespace azt {

const char* MethodName(Method method) {
  switch (method) {
    case Method::kEuler1d:
      return "euler1d";
    case Method::kEuler3d:
      return "euler3d";
    case Method::kBatch:
      return "batch";
  }
  return "unknown";
}

bool ParseMethod(const std::string& name, Method* method) {
  if (name == "euler1d") {
    *method = Method::kEuler1d;
  } else if (name == "euler3d") {
    *method = Method::kEuler3d;
  } else if (name == "batch") {
    *method = Method::kBatch;
  } else {
    return false;
  }
  return true;
}

}  // namespace azt
