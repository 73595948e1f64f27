// Whole-file reads and atomic writes, with errors that name the file.

#include "services/base/files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "services/base/error.h"

namespace seek {
namespace {

TEST(Files, WritesAtomicallyAndReadsBack) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "seek_files_test";
  std::filesystem::remove_all(dir);
  const std::string path = (dir / "sub" / "a.txt").string();
  write_text_file(path, "one\ntwo\n");
  EXPECT_EQ(read_text_file(path), "one\ntwo\n");
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  std::filesystem::remove_all(dir);
}

TEST(Files, AMissingFileIsAnInputErrorNamingIt) {
  try {
    read_text_file("/nonexistent/seek.txt");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/nonexistent/seek.txt: cannot open"));
  }
}

}  // namespace
}  // namespace seek
