// Running the cvarl program from a CLI test: its exit code and what it
// printed, each stream captured in a file of the test's directory.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace cvarl::testing {

struct Outcome {
  int rc;
  std::string out, err;
};

// The bytes of a file ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `cvarl ARGS` with stdout and stderr sent to DIR/stdout and DIR/stderr.
inline Outcome run_cvarl(const std::string& args, const std::filesystem::path& dir) {
  const std::string cmd = std::string(CVARL_BINARY) + " " + args + " > " +
                          (dir / "stdout").string() + " 2> " + (dir / "stderr").string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "stdout"),
          slurp(dir / "stderr")};
}

}  // namespace cvarl::testing
