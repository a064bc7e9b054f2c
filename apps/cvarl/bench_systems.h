// `cvarl bench systems`: the benchmark class's systems of one set written as
// files (docs/sysid.md, "Systems of the benchmark class" and "Speed"), so
// that `cvarl identify` and other programs can be timed on the very records
// tests/sysid/class_systems_test.cc identifies in process.
#pragma once

#include <string>

namespace cvarl::app {

// Systems per set of the benchmark class; system i of set s has seed
// sysid::class_seed(s, i).
constexpr int kClassSystemsPerSet = 12;

// Writes DIR/system-<i>.csv (columns u1..um, y1..yq: the training record
// sysid::class_training_record, numbers in shortest
// round-trip form) and DIR/system-<i>.truth.json (the true model, save_model)
// for i = 0 .. 11, each file atomically, creating DIR if missing; prints one
// line per system. Everything is generated before the first file is written.
// Throws InputError when DIR is a file or cannot be created or written.
int bench_systems(int set, const std::string& out_dir);

}  // namespace cvarl::app
