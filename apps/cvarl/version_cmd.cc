// `cvarl version`: the program version and the libraries it was built with.
#include <cstdio>

#include <Eigen/Core>

#include "command.h"

namespace {
cvarl::app::Command kVersion("version", "Print the version and library versions", [](CLI::App& sub) {
  sub.footer("Example: cvarl version");
  return [] {
    std::printf("cvarl %s\nEigen %d.%d.%d\n", CVARL_VERSION, EIGEN_WORLD_VERSION,
                EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
    return 0;
  };
});
}  // namespace
