// Whole-file reads and atomic writes. Every file handpose writes goes through WriteFileAtomically: the
// bytes land in a temporary file beside the target, are flushed to disk, and replace the target with a
// rename, so a crash or a full disk never leaves a half-written file and never destroys the old one.
// A symbolic link is followed (the file it names is replaced, the link stays), and a device or FIFO
// (/dev/null, a pipe) is written through, never replaced by a regular file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace handpose {

// The whole content of a file. Throws Error naming the file if it is missing or unreadable.
std::vector<std::uint8_t> ReadFileBytes(const std::filesystem::path& path);
std::string ReadFileText(const std::filesystem::path& path);

// Writes bytes to path atomically (temporary file, fsync, rename). Creates missing parent folders.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);
void WriteFileAtomically(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes);
// The pieces one after another, without joining them in memory first (model files of ~1 GB).
void WriteFileAtomically(const std::filesystem::path& path, std::initializer_list<std::string_view> pieces);

// For libraries that write by path (matio, OpenCV): write(temporary) writes the file at a temporary
// path beside path, which is then flushed and renamed over path. If write throws, the temporary is
// removed and path is left as it was.
// Throws Error naming path when no file can be written there: path is a folder, or its folder cannot
// be made or written to. For tools, before a long job, so that a bad output is found before the work;
// it makes nothing (the writers make missing folders when they write).
void CheckOutputPath(const std::filesystem::path& path);
// Throws Error naming `named` when folder cannot be written into, or made in the nearest folder above
// it that exists (a file in the way, a read-only file system, no permission). Makes nothing.
void CheckOutputFolder(const std::filesystem::path& folder, const std::filesystem::path& named);
// Makes path's missing parent folders (after a symbolic link); throws Error naming path.
void MakeParentFolder(const std::filesystem::path& path);

// Removes from folder (not below it) the temporaries that writers on this machine left when they were
// killed mid-write: the hidden ".NAME.tmp.HOST.PID.ID" files whose HOST is this machine and whose
// process has ended. Another machine's (a shared folder) and a live process's stay. The long jobs
// call it on their output folders when they start, so that a resumed job leaves none. Returns how
// many it removed.
int RemoveDeadWritersTemporaries(const std::filesystem::path& folder);

// For writers that stream a file over a long job (track's poses.jsonl): where to write it until it is
// finished, path + suffix beside the file path names (after a symbolic link), or a temporary file in
// the system's temporary folder when path is a device or FIFO; then MoveFileOver(written, path)
// renames it over that file, or copies its bytes into the device or FIFO and removes it.
std::filesystem::path StagingPathFor(const std::filesystem::path& path, const std::string& suffix);
void MoveFileOver(const std::filesystem::path& written, const std::filesystem::path& path);

void WriteFileThroughTemporary(const std::filesystem::path& path,
                               const std::function<void(const std::filesystem::path& temporary)>& write);

}  // namespace handpose
