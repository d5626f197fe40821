// azt: IMU-based azimuth transfer. The command line lives in the azt_cli
// library (cli.h); this file only starts logging and hands over argv.
#include <glog/logging.h>

#include <iostream>
#include <string>
#include <vector>

#include "apps/azt/cli.h"
#include "apps/azt/command.h"

int main(int argc, char** argv) {
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_ERROR;
  google::InitGoogleLogging(argv[0]);
  azt::cli::SetInvocation(argc, argv);
  return azt::cli::Run(std::vector<std::string>(argv + 1, argv + argc),
                       std::cout, std::cerr);
}
