#include "handpose/core/file_io.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

using testing::TempDir;

std::size_t FilesIn(const std::filesystem::path& dir) {
  std::size_t count = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++count;
  return count;
}

TEST(FileIo, AtomicWriteCreatesFoldersAndReplaces) {
  TempDir dir;
  const auto path = dir / "a" / "b" / "out.txt";
  WriteFileAtomically(path, std::string_view("first"));
  WriteFileAtomically(path, std::string_view("second"));
  EXPECT_EQ(ReadFileText(path), "second");
  EXPECT_EQ(FilesIn(dir / "a" / "b"), 1u) << "no temporary file may be left behind";
}

TEST(FileIo, FailedWriteLeavesTheOldFileIntact) {
  TempDir dir;
  const auto path = dir / "labels.txt";
  WriteFileAtomically(path, std::string_view("precious"));
  EXPECT_THROW(WriteFileThroughTemporary(path,
                                         [](const std::filesystem::path& temporary) {
                                           testing::WriteBytes(temporary, "half-writ");
                                           throw Error("disk full");
                                         }),
               Error);
  EXPECT_EQ(ReadFileText(path), "precious");
  EXPECT_EQ(FilesIn(dir.path()), 1u);
}

TEST(FileIo, WriteThroughTemporaryReplacesOnSuccess) {
  TempDir dir;
  const auto path = dir / "out.bin";
  WriteFileThroughTemporary(path, [](const std::filesystem::path& temporary) { testing::WriteBytes(temporary, "ok"); });
  EXPECT_EQ(ReadFileText(path), "ok");
  EXPECT_THROW(WriteFileThroughTemporary(path, [](const std::filesystem::path&) {}), Error)
      << "a writer that wrote nothing is an error";
  EXPECT_EQ(ReadFileText(path), "ok");
}

TEST(FileIo, ReadingMissingFilesAndFoldersIsAnError) {
  TempDir dir;
  EXPECT_THROW(ReadFileBytes(dir / "missing"), Error);
  EXPECT_THROW(ReadFileText(dir.path()), Error);
  EXPECT_THROW(WriteFileAtomically(dir.path(), std::string_view("x")), Error) << "a folder cannot be replaced";
}

}  // namespace
}  // namespace handpose
