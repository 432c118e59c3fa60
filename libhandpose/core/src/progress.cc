#include "handpose/core/progress.h"

#include <unistd.h>

#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace handpose {
namespace {

constexpr int kBarWidth = 30;
// Plain-line mode prints at most once per this many percent.
constexpr int kLinePercentStep = 10;
constexpr auto kMinTerminalInterval = std::chrono::milliseconds(100);

std::string FormatSeconds(double seconds) {
  std::ostringstream text;
  if (seconds < 60) {
    text << std::fixed << std::setprecision(1) << seconds << "s";
  } else {
    const auto total = static_cast<long>(seconds);
    text << total / 3600 << "h" << std::setw(2) << std::setfill('0') << (total / 60) % 60 << "m" << std::setw(2)
         << total % 60 << "s";
  }
  return text.str();
}

}  // namespace

ProgressPrinter::ProgressPrinter(std::string label, std::ostream& stream, bool is_terminal)
    : label_(std::move(label)), stream_(stream), is_terminal_(is_terminal),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

ProgressPrinter::~ProgressPrinter() { Finish(); }

void ProgressPrinter::Update(std::int64_t done, std::int64_t total) {
  std::lock_guard lock(mutex_);
  done_ = done;
  total_ = total;
  if (finished_ || total <= 0) return;
  const int percent = static_cast<int>(100 * done / total);
  const auto now = std::chrono::steady_clock::now();
  if (is_terminal_) {
    if (now - last_print_ < kMinTerminalInterval && done < total) return;
  } else if (percent / kLinePercentStep == last_percent_printed_ / kLinePercentStep || done >= total) {
    return;  // the last line is printed by Finish
  }
  last_percent_printed_ = percent;
  last_print_ = now;
  Print(false);
}

void ProgressPrinter::Finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (total_ > 0) Print(true);
}

ProgressCallback ProgressPrinter::Callback() {
  return [this](std::int64_t done, std::int64_t total) { Update(done, total); };
}

void ProgressPrinter::Print(bool final_line) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fraction = total_ > 0 ? static_cast<double>(done_) / static_cast<double>(total_) : 0;
  std::ostringstream line;
  line << label_ << " ";
  if (is_terminal_) {
    const int filled = static_cast<int>(fraction * kBarWidth);
    line << "[" << std::string(static_cast<std::size_t>(filled), '#')
         << std::string(static_cast<std::size_t>(kBarWidth - filled), ' ') << "] ";
  }
  line << done_ << "/" << total_ << " (" << static_cast<int>(100 * fraction) << "%) " << FormatSeconds(elapsed);
  if (!final_line && fraction > 0) line << ", ~" << FormatSeconds(elapsed * (1 - fraction) / fraction) << " left";
  if (is_terminal_) {
    stream_ << "\r" << line.str() << "\033[K" << (final_line ? "\n" : "") << std::flush;
  } else {
    stream_ << line.str() << "\n" << std::flush;
  }
}

bool StandardErrorIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

}  // namespace handpose
