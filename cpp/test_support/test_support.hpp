// A minimal check harness for the C++ unit tests: CHECK records a failure and goes on,
// test_exit_code() turns the count into the process's exit code for ctest.
#pragma once

#include <cmath>
#include <cstdio>

namespace pigeon_test {

inline int& failure_count() {
  static int count = 0;
  return count;
}

inline int test_exit_code() {
  if (failure_count() == 0) {
    std::printf("all checks passed\n");
    return 0;
  }
  std::printf("%d check(s) failed\n", failure_count());
  return 1;
}

}  // namespace pigeon_test

#define CHECK(condition)                                                        \
  do {                                                                          \
    if (!(condition)) {                                                         \
      std::printf("%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #condition); \
      ++pigeon_test::failure_count();                                           \
    }                                                                           \
  } while (0)

#define CHECK_NEAR(actual, expected, tolerance)                                                                \
  do {                                                                                                         \
    const double check_actual_value = (actual);                                                                \
    const double check_expected_value = (expected);                                                            \
    if (!(std::fabs(check_actual_value - check_expected_value) <= (tolerance))) {                              \
      std::printf("%s:%d: CHECK_NEAR failed: %s = %.9g, expected %.9g +- %.3g\n", __FILE__, __LINE__, #actual, \
                  check_actual_value, check_expected_value, (double)(tolerance));                              \
      ++pigeon_test::failure_count();                                                                          \
    }                                                                                                          \
  } while (0)
