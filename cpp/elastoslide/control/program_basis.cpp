#include "elastoslide/control/program_basis.hpp"

#include <string>

#include "elastoslide/error.hpp"

namespace elastoslide {

BasisProgram::BasisProgram(Basis basis, VecX coefficients)
    : basis_(std::move(basis)), coefficients_(std::move(coefficients)) {
  require(basis_ != nullptr, "a basis program needs a basis");
  require(coefficients_.size() == basis_->size(), "a basis program of " + std::to_string(basis_->size()) +
                                                      " functions needs as many coefficients, got " +
                                                      std::to_string(coefficients_.size()));
  require(coefficients_.allFinite(), "a basis program's coefficients must be finite");
}

Scalar BasisProgram::value(Scalar t) const {
  basis_->evaluate(t, work_);
  return work_.dot(coefficients_);
}

}  // namespace elastoslide
