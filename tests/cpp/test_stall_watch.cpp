// The stall rule (time/stall_watch.hpp): a run stalls when a quarter of its last 100 step
// attempts failed to converge while the accepted ones used, by their median, under a tenth
// of their error allowance; error rejections are not failures, and an error-limited run
// (accepted steps near their allowance) never stalls however many attempts fail.
#include <gtest/gtest.h>

#include "elastoslide/time/stall_watch.hpp"

using namespace elastoslide;

namespace {

// `failures` failed attempts spread among 100, the others accepted at `ratio`.
StallWatch attempts(int failures, Scalar ratio) {
  StallWatch watch;
  for (int k = 0; k < 100; ++k) {
    if (k % 4 == 0 && k / 4 < failures) watch.failed(1e-5);
    else watch.accepted(1e-5, ratio);
  }
  return watch;
}

}  // namespace

TEST(StallWatch, AQuarterOfFailedAttemptsOnStepsFarBelowTheirErrorStalls) {
  EXPECT_TRUE(attempts(25, 0.01).stalled());
  EXPECT_FALSE(attempts(24, 0.01).stalled());
  const StallWatch::Summary s = attempts(25, 0.01).summary();
  EXPECT_EQ(s.failures, 25);
  EXPECT_EQ(s.accepted, 75);
  EXPECT_DOUBLE_EQ(s.median_error_ratio, 0.01);
}

TEST(StallWatch, StepsLimitedByTheirErrorNeverStall) {
  EXPECT_FALSE(attempts(25, 0.5).stalled());
  EXPECT_FALSE(attempts(25, 0.1).stalled());
}

TEST(StallWatch, JudgesTheLastHundredAttemptsOnly) {
  StallWatch watch;
  for (int k = 0; k < 99; ++k) (k % 2 ? watch.failed(1e-6) : watch.accepted(1e-6, 0.0));
  EXPECT_FALSE(watch.stalled()) << "99 attempts: the window is not full";
  watch.accepted(1e-6, 0.0);
  EXPECT_TRUE(watch.stalled());
  for (int k = 0; k < 76; ++k) watch.accepted(1e-3, 0.5);  // the failures leave the window
  EXPECT_FALSE(watch.stalled());
  EXPECT_LT(watch.summary().failures, 25);
}

TEST(StallWatch, ErrorRejectionsAreNotFailures) {
  StallWatch watch;
  for (int k = 0; k < 100; ++k) (k % 2 ? watch.rejected(1e-4) : watch.accepted(1e-4, 0.01));
  EXPECT_EQ(watch.summary().failures, 0);
  EXPECT_FALSE(watch.stalled());
}
