#include "elastoslide/loads/time_program.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "elastoslide/error.hpp"

namespace elastoslide {

ConstantProgram::ConstantProgram(Scalar c) : c_(c) {
  require(std::isfinite(c), "a constant program needs a finite value, got " + std::to_string(c));
}

PiecewiseLinear::PiecewiseLinear(std::vector<Scalar> times, std::vector<Scalar> values)
    : times_(std::move(times)), values_(std::move(values)) {
  require(!times_.empty(), "a piecewise-linear program needs at least one point");
  require(times_.size() == values_.size(), "a piecewise-linear program needs as many values (" +
                                               std::to_string(values_.size()) + ") as times (" +
                                               std::to_string(times_.size()) + ")");
  for (std::size_t i = 0; i < times_.size(); ++i) {
    require(std::isfinite(times_[i]) && std::isfinite(values_[i]),
            "a piecewise-linear program has a non-finite entry at point " + std::to_string(i));
    require(i == 0 || times_[i] > times_[i - 1],
            "a piecewise-linear program needs strictly increasing times (point " + std::to_string(i) + ")");
  }
  // Slopes of the segments, with the constant continuations (slope 0) at both ends.
  const std::size_t n = times_.size();
  std::vector<Scalar> slope(n + 1, 0.0);
  Scalar largest = 0;
  for (std::size_t i = 1; i < n; ++i) {
    slope[i] = (values_[i] - values_[i - 1]) / (times_[i] - times_[i - 1]);
    largest = std::max(largest, std::abs(slope[i]));
  }
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(slope[i + 1] - slope[i]) > 0.1 * largest) kinks_.push_back(times_[i]);
}

Scalar PiecewiseLinear::value(Scalar t) const {
  if (t <= times_.front()) return values_.front();
  if (t >= times_.back()) return values_.back();
  const std::size_t k = std::upper_bound(times_.begin(), times_.end(), t) - times_.begin();
  const Scalar w = (t - times_[k - 1]) / (times_[k] - times_[k - 1]);
  return (1 - w) * values_[k - 1] + w * values_[k];
}

namespace {

// The first kink c of p with c + offset > t: p's own kinks, shifted by offset, strictly
// after t also where t − offset rounds below a kink that c + offset rounds back to t.
Scalar kink_after(const TimeProgram& p, Scalar t, Scalar offset) {
  Scalar c = p.next_kink(t - offset);
  while (c + offset <= t) c = p.next_kink(c);
  return c + offset;
}

}  // namespace

Scalar PiecewiseLinear::next_kink(Scalar t) const {
  const auto k = std::upper_bound(kinks_.begin(), kinks_.end(), t);
  return k == kinks_.end() ? INFINITY : *k;
}

namespace {

void require_finite(Scalar v, const char* what) {
  require(std::isfinite(v), std::string(what) + " must be finite, got " + std::to_string(v));
}

void require_duration(Scalar v, const char* what) {
  require(std::isfinite(v) && v >= 0, std::string(what) + " must be a finite duration >= 0 [s], got " +
                                          std::to_string(v));
}

}  // namespace

Trapezoid::Trapezoid(Scalar rise, Scalar hold, Scalar fall, Scalar start, Scalar amplitude)
    : rise_(rise), hold_(hold), fall_(fall), start_(start), amplitude_(amplitude) {
  require_duration(rise, "rise");
  require_duration(hold, "hold");
  require_duration(fall, "fall");
  require_finite(start, "start");
  require_finite(amplitude, "amplitude");
}

Scalar Trapezoid::value(Scalar t) const {
  const Scalar s = t - start_;
  if (s <= 0) return 0;
  if (s < rise_) return amplitude_ * s / rise_;
  if (s <= rise_ + hold_) return amplitude_;
  if (s < rise_ + hold_ + fall_) return amplitude_ * (rise_ + hold_ + fall_ - s) / fall_;
  return 0;
}

Scalar Trapezoid::next_kink(Scalar t) const {
  for (Scalar corner : {start_, start_ + rise_, start_ + rise_ + hold_, start_ + rise_ + hold_ + fall_})
    if (corner > t) return corner;
  return INFINITY;
}

PulseTrain::PulseTrain(Program pulse, Scalar period, int count)
    : pulse_(std::move(pulse)), period_(period), count_(count) {
  require(pulse_ != nullptr, "a pulse train needs a pulse program");
  require(std::isfinite(period) && period > 0, "the pulse train period must be > 0 [s], got " + std::to_string(period));
  require(count >= 0, "the pulse count must be >= 0 (0: forever), got " + std::to_string(count));
}

Scalar PulseTrain::value(Scalar t) const {
  if (t < 0) return pulse_->value(t);
  const Scalar k = std::floor(t / period_);
  if (count_ > 0 && k >= count_) return pulse_->value(t - (count_ - 1) * period_);
  return pulse_->value(t - k * period_);
}

Scalar PulseTrain::next_kink(Scalar t) const {
  if (t < 0) return std::min(pulse_->next_kink(t), Scalar(0));
  const Scalar k = std::floor(t / period_);
  if (count_ > 0 && k >= count_) return kink_after(*pulse_, t, (count_ - 1) * period_);  // the last pulse runs on
  // Within period k: the pulse's next kink, or the start of the next pulse, if any.
  const Scalar next_pulse = count_ == 0 || k + 1 < count_ ? (k + 1) * period_ : INFINITY;
  return std::min(kink_after(*pulse_, t, k * period_), next_pulse);
}

Sine::Sine(Scalar amplitude, Scalar period, Scalar phase) : amplitude_(amplitude), period_(period), phase_(phase) {
  require_finite(amplitude, "amplitude");
  require(std::isfinite(period) && period > 0, "the sine period must be > 0 [s], got " + std::to_string(period));
  require_finite(phase, "phase");
}

Scalar Sine::value(Scalar t) const { return amplitude_ * std::sin(2 * M_PI * t / period_ + phase_); }

SumProgram::SumProgram(std::vector<Program> terms) : terms_(std::move(terms)) {
  for (const Program& p : terms_) require(p != nullptr, "a sum of programs has a missing term");
}

Scalar SumProgram::value(Scalar t) const {
  Scalar v = 0;
  for (const Program& p : terms_) v += p->value(t);
  return v;
}

Scalar SumProgram::next_kink(Scalar t) const {
  Scalar next = INFINITY;
  for (const Program& p : terms_) next = std::min(next, p->next_kink(t));
  return next;
}

Scalar ScaledShifted::next_kink(Scalar t) const { return kink_after(*program_, t, shift_); }

ScaledShifted::ScaledShifted(Program program, Scalar factor, Scalar shift)
    : program_(std::move(program)), factor_(factor), shift_(shift) {
  require(program_ != nullptr, "a scaled program needs a program");
  require_finite(factor, "scale factor");
  require_finite(shift, "time shift");
}

}  // namespace elastoslide
