#pragma once
/// @file error.hpp
/// Typed exceptions. Bindings map InputError to Python's ValueError and
/// SolverError to elastoslide.SolverError.

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace elastoslide {

/// Bad input: non-physical parameters, NaN, broken meshes, wrong shapes.
class InputError : public std::invalid_argument {
public:
  using std::invalid_argument::invalid_argument;
};

/// A solve that did not succeed: no Newton convergence, an inverted element,
/// a singular matrix. Carries where it happened and the residual history.
class SolverError : public std::runtime_error {
public:
  SolverError(const std::string& what, double time = 0.0, std::vector<double> residuals = {})
      : std::runtime_error(what), time_(time), residuals_(std::move(residuals)) {}
  double time() const { return time_; }
  const std::vector<double>& residuals() const { return residuals_; }

private:
  double time_;
  std::vector<double> residuals_;
};

/// Throws InputError(message) unless `condition` holds.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}

/// A number for a message, to 6 significant digits.
inline std::string six_digits(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

}  // namespace elastoslide
