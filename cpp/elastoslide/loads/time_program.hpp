#pragma once
/// @file time_program.hpp
/// Time programs f(t) of loads: immutable, shared between loads, evaluated once per
/// step by the integrator.

#include <cmath>
#include <memory>
#include <vector>

#include "elastoslide/types.hpp"

namespace elastoslide {

class TimeProgram {
public:
  virtual ~TimeProgram() = default;
  /// Value at time t [s] (units of the load it scales).
  virtual Scalar value(Scalar t) const = 0;
  /// The first time after t at which the slope jumps (a knot, a pulse's corner) [s], or
  /// +∞: the step control lands on it, as an error estimate from two accelerations cannot
  /// see a kink that a step straddles (Program I's CoM error: 4.4 % straddling, 1.8 %
  /// landing). Programs that do not know their kinks (e.g. Python callables) say +∞.
  virtual Scalar next_kink(Scalar) const { return INFINITY; }
};

using Program = std::shared_ptr<const TimeProgram>;

/// f(t) = c.
class ConstantProgram final : public TimeProgram {
public:
  explicit ConstantProgram(Scalar c);
  Scalar value(Scalar) const override { return c_; }

private:
  Scalar c_;
};

/// Linear interpolation in a table (t_i, f_i), t strictly increasing; constant
/// beyond its ends. Its kinks are the knots where the slope jumps by more than a tenth
/// of the table's largest slope: the corners of a pulse, not the knots of a smooth curve
/// tabulated finely (a sine sampled at T/100 jumps by 2π/100 of its largest slope),
/// which would cap the step at the table's spacing.
class PiecewiseLinear final : public TimeProgram {
public:
  PiecewiseLinear(std::vector<Scalar> times, std::vector<Scalar> values);
  Scalar value(Scalar t) const override;
  Scalar next_kink(Scalar t) const override;
  const std::vector<Scalar>& times() const { return times_; }
  const std::vector<Scalar>& values() const { return values_; }

private:
  std::vector<Scalar> times_, values_, kinks_;
};

/// Trapezoid pulse: 0 until `start`, linear rise to `amplitude` over `rise`, held for
/// `hold`, linear fall to 0 over `fall`, then 0. Durations ≥ 0.
class Trapezoid final : public TimeProgram {
public:
  Trapezoid(Scalar rise, Scalar hold, Scalar fall, Scalar start, Scalar amplitude);
  Scalar value(Scalar t) const override;
  Scalar next_kink(Scalar t) const override;

private:
  Scalar rise_, hold_, fall_, start_, amplitude_;
};

/// `count` repetitions of `pulse` every `period` (the pulse's own time starting at 0 in
/// each period; count = 0: forever).
class PulseTrain final : public TimeProgram {
public:
  PulseTrain(Program pulse, Scalar period, int count);
  Scalar value(Scalar t) const override;
  /// The pulse's kinks in each period, and the period boundaries.
  Scalar next_kink(Scalar t) const override;

private:
  Program pulse_;
  Scalar period_;
  int count_;
};

/// A sin(2π t / T + φ).
class Sine final : public TimeProgram {
public:
  Sine(Scalar amplitude, Scalar period, Scalar phase);
  Scalar value(Scalar t) const override;

private:
  Scalar amplitude_, period_, phase_;
};

/// Σ_k f_k(t).
class SumProgram final : public TimeProgram {
public:
  explicit SumProgram(std::vector<Program> terms);
  Scalar value(Scalar t) const override;
  Scalar next_kink(Scalar t) const override;

private:
  std::vector<Program> terms_;
};

/// c f(t − s): a program scaled by `factor` and delayed by `shift`.
class ScaledShifted final : public TimeProgram {
public:
  ScaledShifted(Program program, Scalar factor, Scalar shift);
  Scalar value(Scalar t) const override { return factor_ * program_->value(t - shift_); }
  Scalar next_kink(Scalar t) const override;

private:
  Program program_;
  Scalar factor_, shift_;
};

}  // namespace elastoslide
