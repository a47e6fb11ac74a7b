// A row of the docs' validation page, asserted and recorded: each helper checks the tolerance
// with a GoogleTest expectation and appends the measured number, one JSON line, to
// $ELASTOSLIDE_VALIDATION_DIR/cpp.jsonl (when that variable is set: `make test` sets it to
// build/validation). The pytest session merges the lines into build/validation/report.json,
// from which the docs build renders docs/validation.md's tables (tests/python/validation_report.py).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace validation {

inline std::string json_number(double x) {
  if (!std::isfinite(x)) return "NaN";
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", x);
  return text;
}

// relation: "below" (value < tolerance), "above" (value > tolerance), "rel" (|value − reference|
// ≤ tolerance |reference|), "abs" (|value − reference| ≤ tolerance).
inline void record(const std::string& name, double value, double tolerance, const std::string& relation,
                   double reference, bool passed, const std::string& unit) {
  const char* directory = std::getenv("ELASTOSLIDE_VALIDATION_DIR");
  if (directory == nullptr || *directory == '\0') return;
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string id = test ? std::string(test->test_suite_name()) + "." + test->name() : "";
  std::ofstream out(std::string(directory) + "/cpp.jsonl", std::ios::app);
  out << "{\"name\": \"" << name << "\", \"value\": " << json_number(value)
      << ", \"tolerance\": " << json_number(tolerance) << ", \"reference\": "
      << (relation == "rel" || relation == "abs" ? json_number(reference) : std::string("null"))
      << ", \"relation\": \"" << relation << "\", \"unit\": \"" << unit << "\", \"test\": \"tests/cpp::" << id
      << "\", \"passed\": " << (passed ? "true" : "false") << "}\n";
}

inline void below(const std::string& name, double value, double bound, const std::string& unit = "") {
  EXPECT_LT(value, bound) << "validation row " << name;
  record(name, value, bound, "below", 0, value < bound, unit);
}

inline void above(const std::string& name, double value, double bound, const std::string& unit = "") {
  EXPECT_GT(value, bound) << "validation row " << name;
  record(name, value, bound, "above", 0, value > bound, unit);
}

inline void near_relative(const std::string& name, double value, double reference, double tolerance,
                          const std::string& unit = "") {
  const bool passed = std::abs(value - reference) <= tolerance * std::abs(reference);
  EXPECT_TRUE(passed) << "validation row " << name << ": " << value << " vs " << reference << " within "
                      << tolerance << " relative";
  record(name, value, tolerance, "rel", reference, passed, unit);
}

inline void near_absolute(const std::string& name, double value, double reference, double tolerance,
                          const std::string& unit = "") {
  const bool passed = std::abs(value - reference) <= tolerance;
  EXPECT_TRUE(passed) << "validation row " << name << ": " << value << " vs " << reference << " within "
                      << tolerance;
  record(name, value, tolerance, "abs", reference, passed, unit);
}

}  // namespace validation
