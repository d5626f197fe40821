#include "apps/azt/common_flags.h"

DEFINE_string(json, "",
              "Write the machine-readable result (SPEC 5) to this file, "
              "atomically; nothing is written for bad input");
