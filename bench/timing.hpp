#pragma once
// Wall-clock timing of the bench's measurements: plain std::chrono, no benchmark library.

#include <algorithm>
#include <chrono>
#include <vector>

namespace bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Makes the compiler assume `value` is read and modified here: defeats hoisting a
/// loop-invariant kernel call out of the timing loop and dead-code elimination.
template <class T>
void escape(T& value) {
  asm volatile("" : : "r"(&value) : "memory");
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Median and minimum wall time of repeated calls of fn(), after an untimed warm-up call
/// and a call that sizes the sample: at least `min_reps` calls and at least `budget`
/// seconds in all, at most `max_reps` calls (short calls are repeated more, so that a
/// burst of noise on the machine does not decide the median).
struct Timing {
  double median = 0, best = 0;
  int repetitions = 0;
};

template <class Fn>
Timing time_repeated(int min_reps, int max_reps, double budget, Fn&& fn) {
  fn();  // warm-up: first-call allocations (e.g. CHOLMOD's factor), caches, thread pool
  auto start = Clock::now();
  fn();
  const double first = seconds_since(start);  // sizes the sample
  const int reps = std::clamp(static_cast<int>(budget / std::max(first, 1e-9)), min_reps, max_reps);
  std::vector<double> t;
  for (int k = 0; k < reps; ++k) {
    start = Clock::now();
    fn();
    t.push_back(seconds_since(start));
  }
  return {median(t), *std::min_element(t.begin(), t.end()), reps};
}

}  // namespace bench
