// Checks of the tools' numeric options, for CLI11's check(): a value that is not a finite number, or
// lies outside what its option means, fails the parse with one line naming the flag, before any work.
// CLI11's PositiveNumber, NonNegativeNumber and Range let NaN through (every comparison with NaN is
// false), and a count without an upper bound lets a typo size an allocation or a loop; these close
// both. Each check reads the value as CLI11 then converts it, so that both see the same number.
#pragma once

#include <cstdint>

#include <CLI/CLI.hpp>

namespace handpose {

// Whether an end of a FiniteRange belongs to it.
enum class RangeEnd { kClosed, kOpen };

// A finite number (not NaN, not infinite, and within a float's range, as some options are floats).
// Adds nothing to the help.
CLI::Validator Finite();

// A finite number > 0 ("POSITIVE" in the help) or >= 0 ("NONNEGATIVE").
CLI::Validator FinitePositive();
CLI::Validator FiniteNonNegative();

// A finite number from min to max ("in [min, max]" in the help); either end may be left out of it:
// FiniteRange(0, 1, RangeEnd::kOpen, RangeEnd::kClosed) is (0, 1].
CLI::Validator FiniteRange(double min, double max, RangeEnd min_end = RangeEnd::kClosed,
                           RangeEnd max_end = RangeEnd::kClosed);

// A whole number from min to max ("in [min, max]"). The bounds of counts that size work or memory
// are far above any real run's.
CLI::Validator Count(std::int64_t min, std::int64_t max);

// The same, or -1 where the option's help gives -1 a meaning (all, unbounded).
CLI::Validator CountOrMinusOne(std::int64_t min, std::int64_t max);

// A seed: any whole number >= 0 (CLI11 reads "-1" into an unsigned option as 2^64 - 1).
CLI::Validator Seed();

// Frames of a dataset or of a run (NYU's training set has 72,757 a camera).
inline constexpr std::int64_t kMaxFrames = 1'000'000;
// Generations, iterations, epochs, rounds and particles.
inline constexpr std::int64_t kMaxSteps = 100'000;
// A camera's number in a dataset (1-based).
inline constexpr std::int64_t kMaxCamera = 100;
// Threads (0: all cores).
inline constexpr std::int64_t kMaxThreads = 1024;

}  // namespace handpose
