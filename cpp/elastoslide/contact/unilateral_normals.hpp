#pragma once
/// @file unilateral_normals.hpp
/// Unilateral contact's normal forces on the contact points (penalty_contact.hpp): the
/// penalty N_a = k A_a max(0, −g_a) of each Newton iterate with its tangent, and the lagged
/// N_a friction takes (the step start's, then a solve's solution's, the step solved again
/// until they stay: Incremental Potential Contact's lagged updates, Li et al., ACM TOG
/// 39(4) 2020, §5.1), so that friction does not couple to u_Y within a solve: its tangent
/// has no ∂N/∂u term, which made it non-symmetric and let Newton cycle where points open
/// and close.

#include <vector>

#include "elastoslide/contact/penalty_contact.hpp"
#include "elastoslide/contact/rough_plane.hpp"
#include "elastoslide/model/model.hpp"

namespace elastoslide {

class UnilateralNormals {
public:
  /// `stiffness` k [Pa/m] (0: 100 E / h, h = √A of the smallest face of `faces`);
  /// `weight` m g [N], whose mean share per point sets the lag's tolerance.
  UnilateralNormals(const Model& model, const ContactZone& zone, const std::vector<Face>& faces, Scalar stiffness,
                    Scalar weight);

  /// Y + u_Y at contact point c for the full displacement u [m].
  Scalar gap(const NodeArray& u, std::size_t c) const;
  /// N of contact point c at u [N].
  Scalar normal(const NodeArray& u, std::size_t c) const { return penalty_normal(gap(u, c), stiffness_[c]).force; }
  /// k A_a per point [N/m].
  const std::vector<Scalar>& stiffness() const { return stiffness_; }

  /// Adds −N_a e_Y at u to `residual` and tangent_scale · k A_a to the tangent's diagonal
  /// on the penetrating points; the N_a are the evaluated ones until the next call.
  void add_forces(const NodeArray& u, VecX& residual, SparseMatrix* tangent, Scalar tangent_scale);

  /// The N_a friction takes (lagged).
  const std::vector<Scalar>& lagged() const { return lagged_; }
  /// The N_a of the accepted state.
  const std::vector<Scalar>& accepted() const { return accepted_; }
  /// A step starts from the accepted state's N_a (a rejected attempt may have moved them).
  void start_step() { lagged_ = accepted_; }
  /// The lagged N_a to the last add_forces()'s (a solve's solution), if they moved by
  /// more than 1e-3 of the mean weight share; true if so.
  bool update_lagged();
  void set_lagged(const std::vector<Scalar>& normal) { lagged_ = normal; }
  /// The accepted (and lagged) N_a to those at u.
  void set_accepted(const NodeArray& u);
  /// Moves the accepted N_a to the step's end u (free DOFs u_end, from u_start) and returns
  /// their trapezoidal work over the step [J]: the floor's normal force is an external
  /// force of the body.
  Scalar accept(const VecX& u_start, const VecX& u_end, const NodeArray& u);

private:
  const Model& model_;
  const std::vector<Index>& nodes_;
  std::vector<Index> equations_, slots_;  // per point the Y equation and its diagonal slot (−1: held)
  std::vector<Scalar> stiffness_, evaluated_, accepted_, lagged_;
  Scalar share_;  // the mean weight share per point [N]
};

}  // namespace elastoslide
