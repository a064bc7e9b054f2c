#include "bench_systems.h"

#include <fmt/format.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <system_error>
#include <vector>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/sysid/random_system.h"

namespace cvarl::app {

namespace {

namespace fs = std::filesystem;

// One episode as CSV: header u1..um, y1..yq, then one row per sample with
// every number in its shortest round-trip form (read_csv gives back the
// same doubles).
std::string record_csv(const sysid::Dataset& data) {
  const sysid::Sequence& e = data.episodes.front();
  std::string text;
  std::vector<std::string> names = data.input_names;
  names.insert(names.end(), data.output_names.begin(), data.output_names.end());
  text += fmt::format("{}\n", fmt::join(names, ","));
  auto out = std::back_inserter(text);
  for (Eigen::Index t = 0; t < e.y.rows(); ++t) {
    for (Eigen::Index c = 0; c < e.u.cols(); ++c) fmt::format_to(out, "{},", e.u(t, c));
    for (Eigen::Index c = 0; c < e.y.cols(); ++c) {
      fmt::format_to(out, "{}", e.y(t, c));
      text += c + 1 < e.y.cols() ? ',' : '\n';
    }
  }
  return text;
}

struct SystemFiles {
  sysid::ClassSystem system;
  std::uint64_t seed = 0;
  std::string csv;
};

void check_not_a_file(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw InputError("--out: " + dir.string() + " is a file, expected a directory");
  }
}

void make_directory(const fs::path& dir) {
  check_not_a_file(dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("--out: cannot create " + dir.string() + ": " + ec.message());
}

}  // namespace

int bench_systems(int set, const std::string& out_dir) {
  const fs::path dir(out_dir);
  check_not_a_file(dir);
  std::vector<SystemFiles> files;
  for (int i = 0; i < kClassSystemsPerSet; ++i) {
    SystemFiles f;
    f.seed = sysid::class_seed(set, i);
    f.system = sysid::class_system(f.seed);
    f.csv = record_csv(sysid::class_training_record(f.system, f.seed));
    files.push_back(std::move(f));
  }
  make_directory(dir);
  for (int i = 0; i < kClassSystemsPerSet; ++i) {
    const SystemFiles& f = files[static_cast<std::size_t>(i)];
    const std::string stem = fmt::format("system-{}", i);
    write_file_atomic(dir / (stem + ".csv"), f.csv);
    sysid::save_model(f.system.system, dir / (stem + ".truth.json"));
    const sysid::Model& s = f.system.system;
    std::printf("%s n=%d m=%d q=%d N=%ld seed=%llu\n", stem.c_str(), s.n, s.m, s.q, f.system.rows,
                static_cast<unsigned long long>(f.seed));
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace cvarl::app
