#include "handpose/core/file_io.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <thread>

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

TEST(FileIo, ASymbolicLinkIsFollowedAndKept) {
  TempDir dir;
  const auto real = dir / "real.txt";
  const auto link = dir / "link.txt";
  WriteFileAtomically(real, std::string_view("old"));
  std::filesystem::create_symlink(real, link);
  WriteFileAtomically(link, std::string_view("new"));
  EXPECT_TRUE(std::filesystem::is_symlink(link)) << "the link must not be replaced by a file";
  EXPECT_EQ(ReadFileText(real), "new");
  EXPECT_EQ(FilesIn(dir.path()), 2u);
}

TEST(FileIo, ADeviceIsWrittenThroughNotReplaced) {
  const std::filesystem::path null_device = "/dev/null";
  ASSERT_TRUE(std::filesystem::is_character_file(null_device));
  WriteFileAtomically(null_device, std::string_view("report"));
  WriteFileThroughTemporary(null_device, [](const std::filesystem::path& temporary) {
    testing::WriteBytes(temporary, "picture");
  });
  EXPECT_TRUE(std::filesystem::is_character_file(null_device));
  const std::filesystem::path staging = StagingPathFor(null_device, ".partial");
  EXPECT_NE(staging.parent_path(), null_device.parent_path()) << "never a file in /dev";
  testing::WriteBytes(staging, "lines");
  MoveFileOver(staging, null_device);
  EXPECT_FALSE(std::filesystem::exists(staging));
  EXPECT_TRUE(std::filesystem::is_character_file(null_device));
}

TEST(FileIo, AFifoReceivesTheBytes) {
  TempDir dir;
  const auto fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] {
    std::ifstream in(fifo, std::ios::binary);
    received.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  });
  WriteFileAtomically(fifo, std::string_view("through the pipe"));
  reader.join();
  EXPECT_EQ(received, "through the pipe");
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
  EXPECT_EQ(FilesIn(dir.path()), 1u);
}

TEST(FileIo, StagingBesideARegularFile) {
  TempDir dir;
  const auto path = dir / "poses.jsonl";
  const std::filesystem::path staging = StagingPathFor(path, ".partial");
  EXPECT_EQ(staging, dir / "poses.jsonl.partial");
  testing::WriteBytes(staging, "line\n");
  MoveFileOver(staging, path);
  EXPECT_EQ(ReadFileText(path), "line\n");
  EXPECT_EQ(FilesIn(dir.path()), 1u);
}

TEST(FileIo, OutputPathsAreCheckedBeforeTheWork) {
  TempDir dir;
  EXPECT_THROW(CheckOutputPath(dir.path()), Error) << "a folder";
  EXPECT_THROW(CheckOutputPath(""), Error);
  CheckOutputPath(dir / "new" / "deeper" / "out.json");
  EXPECT_FALSE(std::filesystem::exists(dir / "new")) << "a check makes nothing";
  WriteFileAtomically(dir / "new" / "deeper" / "out.json", "{}\n");
  EXPECT_EQ(ReadFileText(dir / "new" / "deeper" / "out.json"), "{}\n") << "the write makes the folders";
  CheckOutputPath("/dev/null");
  testing::WriteBytes(dir / "file", "x");
  try {
    CheckOutputPath(dir / "file" / "sub" / "out.json");
    ADD_FAILURE() << "a file where a folder must be";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "file").string() + " is a file"), std::string::npos) << e.what();
  }
}

// The temporaries of writers killed mid-write are removed by the next run; those of live writers, of
// other machines and other files stay.
TEST(FileIo, TheTemporariesOfDeadWritersOnThisMachineAreRemoved) {
  TempDir dir;
  // A temporary's name as this process writes it: .out.json.tmp.HOST.PID.ID.
  std::string ours;
  EXPECT_THROW(WriteFileThroughTemporary(dir / "out.json",
                                         [&](const std::filesystem::path& temporary) {
                                           ours = temporary.filename().string();
                                           throw Error("stop");
                                         }),
               Error);
  const std::string pid = std::to_string(::getpid());
  const std::size_t at = ours.rfind("." + pid + ".");
  ASSERT_NE(at, std::string::npos) << ours;
  const std::string prefix = ours.substr(0, at + 1);  // ".out.json.tmp.HOST."
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);  // a process that has ended
  const std::string dead = prefix + std::to_string(child) + ".42";
  const std::string live = prefix + std::to_string(::getppid()) + ".43";
  const std::string mine = prefix + pid + ".44";
  const std::string other_host = ".out.json.tmp.elsewhere." + std::to_string(child) + ".45";
  for (const std::string& name : {dead, live, mine, other_host, std::string("out.json"), std::string(".notes.tmp.1.2")}) {
    testing::WriteBytes(dir / name, "x");
  }
  EXPECT_EQ(RemoveDeadWritersTemporaries(dir.path()), 1);
  EXPECT_FALSE(std::filesystem::exists(dir / dead));
  for (const std::string& name : {live, mine, other_host, std::string("out.json"), std::string(".notes.tmp.1.2")}) {
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
  }
  EXPECT_EQ(RemoveDeadWritersTemporaries(dir / "missing"), 0);
}

}  // namespace
}  // namespace handpose
