// libFuzzer target: the experiment config (experiment/config.h), through the
// same public entry point `cvarl run --config` uses, so the TOML parser,
// [world], [real] and every other table are read as a user's file is.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "cvarl/experiment/config.h"
#include "fuzz_support.h"

namespace {

// One file per fuzzing process, in memory when /dev/shm exists; removed
// when the process exits normally (the end of a -max_total_time run).
const std::filesystem::path& scratch_file() {
  static const std::filesystem::path path = [] {
    std::filesystem::path dir = "/dev/shm";
    if (!std::filesystem::is_directory(dir)) dir = std::filesystem::temp_directory_path();
    return dir / ("cvarl_fuzz_config_" + std::to_string(::getpid()) + ".toml");
  }();
  // Registered after `path` is built, so it runs before `path` is destroyed.
  static const bool cleanup = [] {
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove(scratch_file(), ec);
    });
    return true;
  }();
  static_cast<void>(cleanup);
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using cvarl::fuzz::check;
  const std::filesystem::path& path = scratch_file();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  return cvarl::fuzz::run(path.string(), [&] {
    const auto c = cvarl::experiment::load_experiment_config(path);
    check(c.world.robot_index(cvarl::world::Role::Passer) >= 0 &&
              c.world.robot_index(cvarl::world::Role::Shooter) >= 0,
          "a loaded world has a passer and a shooter");
  });
}
