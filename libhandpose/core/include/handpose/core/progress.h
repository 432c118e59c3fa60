// Progress of long loops. Library functions that run for long take a ProgressCallback and call it as
// work completes; they never print. Tools pass a ProgressPrinter, which draws a bar when its stream is
// a terminal and otherwise writes a plain line every few percent (CI logs, files).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <mutex>
#include <string>

namespace handpose {

// Called with (done, total) work units; may be called from any thread, never concurrently.
using ProgressCallback = std::function<void(std::int64_t done, std::int64_t total)>;

class ProgressPrinter {
 public:
  // label: what is being done ("training tree 2/4"). stream: usually std::cerr. is_terminal decides
  // bar vs lines; pass IsTerminal(stderr) from the tool.
  ProgressPrinter(std::string label, std::ostream& stream, bool is_terminal);
  ~ProgressPrinter();

  void Update(std::int64_t done, std::int64_t total);
  // Prints the final state (100% or where it stopped) and a newline. Called by the destructor too.
  void Finish();
  // A thread-safe callback bound to this printer, for library functions.
  ProgressCallback Callback();

 private:
  void Print(bool final_line);

  std::string label_;
  std::ostream& stream_;
  bool is_terminal_;
  std::mutex mutex_;
  std::int64_t done_ = 0;
  std::int64_t total_ = 0;
  int last_percent_printed_ = -1;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

// Whether the standard error stream is a terminal.
bool StandardErrorIsTerminal();

}  // namespace handpose
