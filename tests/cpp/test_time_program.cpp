// Time programs: values at known instants (exact piecewise-linear and sine formulas),
// composition, rejection of bad parameters, and the kinks the step control lands on.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "elastoslide/error.hpp"
#include "elastoslide/loads/time_program.hpp"

using namespace elastoslide;

namespace {

TEST(PiecewiseLinear, InterpolatesAndHoldsItsEnds) {
  const PiecewiseLinear p({0.0, 1.0, 3.0}, {0.0, 2.0, -2.0});
  EXPECT_DOUBLE_EQ(p.value(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(p.value(0.5), 1.0);
  EXPECT_DOUBLE_EQ(p.value(2.0), 0.0);
  EXPECT_DOUBLE_EQ(p.value(9.0), -2.0);
  EXPECT_THROW(PiecewiseLinear({0.0, 0.0}, {1.0, 2.0}), InputError);
  EXPECT_THROW(PiecewiseLinear({0.0, 1.0}, {1.0}), InputError);
  EXPECT_THROW(PiecewiseLinear({0.0, NAN}, {1.0, 2.0}), InputError);
}

TEST(Trapezoid, RisesHoldsAndFalls) {
  const Trapezoid p(0.1, 0.2, 0.05, 0.5, 3.0);
  EXPECT_DOUBLE_EQ(p.value(0.5), 0.0);
  EXPECT_NEAR(p.value(0.55), 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(p.value(0.7), 3.0);
  EXPECT_NEAR(p.value(0.825), 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(p.value(0.9), 0.0);
  EXPECT_THROW(Trapezoid(-0.1, 0.2, 0.05, 0.0, 1.0), InputError);
  EXPECT_THROW(Trapezoid(0.1, NAN, 0.05, 0.0, 1.0), InputError);
}

TEST(PulseTrain, RepeatsItsPulse) {
  const auto pulse = std::make_shared<Trapezoid>(0.1, 0.1, 0.1, 0.0, 1.0);
  const PulseTrain train(pulse, 0.5, 2);
  EXPECT_DOUBLE_EQ(train.value(0.15), 1.0);
  EXPECT_DOUBLE_EQ(train.value(0.65), 1.0);
  EXPECT_DOUBLE_EQ(train.value(1.15), 0.0);  // only two pulses
  EXPECT_THROW(PulseTrain(pulse, 0.0, 1), InputError);
  EXPECT_THROW(PulseTrain(pulse, 1.0, -1), InputError);
}

TEST(Sine, SumScaleShift) {
  const auto s = std::make_shared<Sine>(2.0, 0.5, 0.0);
  EXPECT_NEAR(s->value(0.125), 2.0, 1e-15);
  const SumProgram sum({s, std::make_shared<ConstantProgram>(1.0)});
  EXPECT_NEAR(sum.value(0.125), 3.0, 1e-15);
  const ScaledShifted shifted(s, -0.5, 0.125);
  EXPECT_NEAR(shifted.value(0.25), -1.0, 1e-15);
  EXPECT_THROW(Sine(1.0, -1.0, 0.0), InputError);
  EXPECT_THROW(ConstantProgram(NAN), InputError);
}

// The kinks of p after t, up to t_end.
std::vector<Scalar> kinks(const TimeProgram& p, Scalar t, Scalar t_end) {
  std::vector<Scalar> out;
  for (Scalar k = p.next_kink(t); k <= t_end; k = p.next_kink(k)) out.push_back(k);
  return out;
}

TEST(NextKink, AreTheKnotsAndCorners) {
  using V = std::vector<Scalar>;
  EXPECT_EQ(kinks(PiecewiseLinear({0.0, 1.0, 3.0}, {0.0, 2.0, -2.0}), -1, 9), (V{0.0, 1.0, 3.0}));
  EXPECT_EQ(kinks(PiecewiseLinear({0.0, 1.0, 3.0}, {0.0, 2.0, -2.0}), 1.0, 9), (V{3.0}));  // strictly after t
  // Program I's tail pulse: rise 0.05, hold 0.2, fall 0.05 from t = 0.
  EXPECT_EQ(kinks(Trapezoid(0.05, 0.2, 0.05, 0.0, 1.2e-3), -1, 1), (V{0.0, 0.05, 0.25, 0.3}));
  // Program II's pulse train: rise 0.02, hold 0.1, fall 0.2, every 0.5 s, twice; the last
  // pulse's kinks and none after it.
  const Program pulse = std::make_shared<Trapezoid>(0.02, 0.1, 0.2, 0.0, 6e-4);
  const V train = kinks(PulseTrain(pulse, 0.5, 2), 0, 5);
  const V expected{0.02, 0.12, 0.32, 0.5, 0.52, 0.62, 0.82};
  ASSERT_EQ(train.size(), expected.size());
  for (std::size_t i = 0; i < train.size(); ++i) EXPECT_NEAR(train[i], expected[i], 1e-15);
  // Sums take every term's kinks; a shift moves them; smooth programs have none.
  const Program ramp = std::make_shared<PiecewiseLinear>(V{0.0, 0.25}, V{0.0, 1.0});
  const Program sine = std::make_shared<Sine>(1.0, 0.5, 0.0);
  EXPECT_EQ(kinks(SumProgram({ramp, sine, std::make_shared<ScaledShifted>(ramp, 2.0, 1.0)}), -1, 9),
            (V{0.0, 0.25, 1.0, 1.25}));
  EXPECT_EQ(sine->next_kink(0.0), INFINITY);
  // One period of a sine tabulated at T/100 is smooth inside (slope jumps of 2π/100 of its
  // largest slope) and ends in a kink (held constant beyond); at T/8 every knot is one
  // (2π/8 > 1/10) but the inflection at T/2, where the chords' slopes are equal.
  for (int n : {100, 8}) {
    V t, f;
    for (int k = 0; k <= n; ++k) t.push_back(0.5 * k / n), f.push_back(std::sin(2 * M_PI * k / n));
    const V found = kinks(PiecewiseLinear(t, f), 0.0, 1.0);
    EXPECT_EQ(found.size(), n == 100 ? 1u : 7u) << n << " points a period";
    EXPECT_EQ(found.back(), 0.5);
  }
  EXPECT_EQ(ConstantProgram(1.0).next_kink(0.0), INFINITY);
}

}  // namespace
