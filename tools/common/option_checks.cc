#include "common/option_checks.h"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

namespace handpose {
namespace {

std::string FormatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

std::string Interval(double min, double max, RangeEnd min_end, RangeEnd max_end) {
  return std::string(min_end == RangeEnd::kClosed ? "[" : "(") + FormatNumber(min) + ", " + FormatNumber(max) +
         (max_end == RangeEnd::kClosed ? "]" : ")");
}

std::string Interval(std::int64_t min, std::int64_t max) {
  return "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
}

// A check of the number CLI11 will store (read as it reads it): finite, in_range, and within a float's
// range, as some options are floats.
CLI::Validator FiniteCheck(const std::function<bool(double)>& in_range, const std::string& requirement,
                           const std::string& description) {
  return CLI::Validator(
      [in_range, requirement](std::string& input) -> std::string {
        double value = 0;
        if (!CLI::detail::lexical_cast(input, value)) return input + " is not a number";
        if (!std::isfinite(value)) return input + " is not a finite number";
        if (!in_range(value)) return "must " + requirement + ", not " + input;
        if (std::abs(value) > FLT_MAX) return input + " is too large (at most " + FormatNumber(FLT_MAX) + ")";
        return {};
      },
      description);
}

CLI::Validator CountCheck(std::int64_t min, std::int64_t max, bool minus_one) {
  const std::string requirement = (minus_one ? "be -1 or a whole number in " : "be a whole number in ") + Interval(min, max);
  const std::string description = (minus_one ? "-1 or in " : "in ") + Interval(min, max);
  return CLI::Validator(
      [min, max, minus_one, requirement](std::string& input) -> std::string {
        std::int64_t value = 0;
        const bool whole = CLI::detail::lexical_cast(input, value);
        if (whole && ((value >= min && value <= max) || (minus_one && value == -1))) return {};
        return "must " + requirement + ", not " + input;
      },
      description);
}

}  // namespace

CLI::Validator Finite() {
  return FiniteCheck([](double) { return true; }, "be a finite number", "");
}

CLI::Validator FinitePositive() {
  return FiniteCheck([](double value) { return value > 0; }, "be > 0", "POSITIVE");
}

CLI::Validator FiniteNonNegative() {
  return FiniteCheck([](double value) { return value >= 0; }, "be >= 0", "NONNEGATIVE");
}

CLI::Validator FiniteRange(double min, double max, RangeEnd min_end, RangeEnd max_end) {
  const std::string interval = Interval(min, max, min_end, max_end);
  return FiniteCheck(
      [=](double value) {
        return (min_end == RangeEnd::kClosed ? value >= min : value > min) &&
               (max_end == RangeEnd::kClosed ? value <= max : value < max);
      },
      "lie in " + interval, "in " + interval);
}

CLI::Validator Count(std::int64_t min, std::int64_t max) { return CountCheck(min, max, false); }

CLI::Validator CountOrMinusOne(std::int64_t min, std::int64_t max) { return CountCheck(min, max, true); }

CLI::Validator Seed() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        std::uint64_t value = 0;
        const std::size_t first = input.find_first_not_of(" \t");
        if (first == std::string::npos || input[first] == '-' || !CLI::detail::lexical_cast(input, value)) {
          return "must be a whole number >= 0, not " + input;
        }
        return {};
      },
      "");
}

}  // namespace handpose
