#pragma once
/// @file stall_watch.hpp
/// Whether a run stalls: its steps limited by Newton's failures, not by their error. Over
/// the last 100 step attempts, 25 or more failed to converge (Newton, or an inverted
/// element) while the accepted ones used, by their median, under a tenth of their error
/// allowance (their error would allow steps twice as long: e ∝ h³). The step control then only cuts
/// and regrows the step around the failures and the run crawls, each step costing tens of
/// Newton iterations, where the contact cycles: on the tipping floor (the bench's W9) 36 of
/// 100 attempts failed, the accepted steps of 1e-6 to 1e-4 s at error ratios 0.00-0.04 with
/// 50-200 iterations each, 0.025 s simulated in 40 s. On the workloads W1-W8 at most 20 of
/// 100 attempts are rejected, for any reason.

#include <algorithm>
#include <array>
#include <cmath>

#include "elastoslide/types.hpp"

namespace elastoslide {

class StallWatch {
public:
  static constexpr int window = 100, failures_to_stall = 25;
  static constexpr Scalar error_use_to_stall = 0.1;

  /// A step attempt of size h: failed to converge, rejected by its error, or accepted with
  /// its error ratio (estimate / allowed).
  void failed(Scalar h) { push({Outcome::failed, h, 0}); }
  void rejected(Scalar h) { push({Outcome::rejected, h, 0}); }
  void accepted(Scalar h, Scalar error_ratio) { push({Outcome::accepted, h, error_ratio}); }

  /// The last `window` attempts, counted.
  struct Summary {
    int failures = 0, accepted = 0;
    Scalar median_error_ratio = 0;     ///< of the accepted ones
    Scalar smallest = 0, largest = 0;  ///< their sizes [s]
  };
  Summary summary() const {
    Summary s;
    s.smallest = INFINITY;
    std::array<Scalar, window> ratios;
    for (int k = 0; k < count_; ++k) {
      const Attempt& a = attempts_[k];
      if (a.outcome == Outcome::failed) ++s.failures;
      if (a.outcome != Outcome::accepted) continue;
      ratios[s.accepted++] = a.error_ratio;
      s.smallest = std::min(s.smallest, a.size);
      s.largest = std::max(s.largest, a.size);
    }
    if (s.accepted) {
      std::nth_element(ratios.begin(), ratios.begin() + s.accepted / 2, ratios.begin() + s.accepted);
      s.median_error_ratio = ratios[s.accepted / 2];
    }
    return s;
  }
  bool stalled() const {
    if (count_ < window) return false;
    const Summary s = summary();
    return s.failures >= failures_to_stall && s.accepted > 0 && s.median_error_ratio < error_use_to_stall;
  }

private:
  enum class Outcome { failed, rejected, accepted };
  struct Attempt {
    Outcome outcome;
    Scalar size, error_ratio;
  };
  void push(const Attempt& a) {
    attempts_[next_] = a;
    next_ = (next_ + 1) % window;
    count_ = std::min(count_ + 1, window);
  }
  std::array<Attempt, window> attempts_{};
  int next_ = 0, count_ = 0;
};

}  // namespace elastoslide
