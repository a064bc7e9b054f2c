#include "cvarl/core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "cvarl/core/error.h"

namespace fs = std::filesystem;

TEST(AtomicFile, WritesAndReadsBackLeavingNoTemporary) {
  fs::path dir = fs::temp_directory_path() / "cvarl_atomic_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  cvarl::write_file_atomic(dir / "a.txt", "hello\n");
  EXPECT_EQ(cvarl::read_text_file(dir / "a.txt"), "hello\n");
  int files = 0;
  for ([[maybe_unused]] auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, UnwritableFolderIsInputError) {
  EXPECT_THROW(cvarl::write_file_atomic("/nonexistent_dir_cvarl/x.txt", "x"), cvarl::InputError);
}

TEST(AtomicFile, DirectoryIsNotAFile) {
  EXPECT_THROW(cvarl::read_text_file(fs::temp_directory_path()), cvarl::InputError);
  EXPECT_THROW(cvarl::write_file_atomic(fs::temp_directory_path(), "x"), cvarl::InputError);
}
