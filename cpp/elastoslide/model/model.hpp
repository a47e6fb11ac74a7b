#pragma once
/// @file model.hpp
/// The one orchestrator of residual and tangent: the solid (mesh, material, element
/// technology, reference geometry computed once), its constraints, its loads (section
/// couples, nodal loads, body force) and its internal active moments. It decides the order of operations; kernels
/// compute, the assembler scatters.

#include <memory>
#include <vector>

#include "elastoslide/assembly/assembler.hpp"
#include "elastoslide/assembly/dof_map.hpp"
#include "elastoslide/element/hex8_kernel.hpp"
#include "elastoslide/loads/active_moment.hpp"
#include "elastoslide/loads/section_couple.hpp"
#include "elastoslide/material/material.hpp"
#include "elastoslide/mesh/hex_mesh.hpp"

namespace elastoslide {

/// A force on each node of a set, scaled in time by LoadState::nodal_load_factors.
struct NodalLoad {
  std::vector<Index> nodes;
  Vec3 force = Vec3::Zero();  ///< force on each node at factor 1 [N]
};

/// Load magnitudes at one instant (or load step).
struct LoadState {
  std::vector<Scalar> couple_moments;  ///< one per couple, about +Y [N·m]
  std::vector<Scalar> nodal_load_factors;  ///< one per nodal load; empty = all 1
  /// One per active moment: M_a at its stations [N·m]; empty = no muscle activity.
  std::vector<std::vector<Scalar>> active_moments;
  Vec3 body_acceleration = Vec3::Zero();  ///< body force per unit mass, e.g. (0, −g, 0) [m/s²]
  /// Displacement of the constrained DOFs (N×3; other entries ignored); empty = zero [m].
  NodeArray prescribed_displacement;
};

/// Scratch of Model::evaluate() and external_forces(), kept by a caller that evaluates
/// repeatedly so that no evaluation allocates (sized on first use).
struct EvaluationBuffers {
  std::vector<Scalar> element_energy;
  NodeArray external_forces;  ///< f_ext (N×3) of the last external_forces() into these buffers
  NodeArray positions;
};

/// Residual pieces at one state, for reports and reactions.
struct Evaluation {
  Index inverted_element = -1;  ///< the lowest-numbered element with det F ≤ 0, or −1
  bool admissible() const { return inverted_element < 0; }
  Scalar strain_energy = 0;  ///< [J]
};

class Model {
public:
  /// `constrained`: (node, component) pairs held at zero displacement.
  Model(HexMesh mesh, Material material, ElementTechnology technology, std::vector<NodeComponent> constrained,
        std::vector<SectionCouple> couples, std::vector<NodalLoad> nodal_loads = {},
        std::vector<ActiveMoment> active_moments = {});

  const HexMesh& mesh() const { return mesh_; }
  const Material& material() const { return material_; }
  ElementTechnology technology() const { return technology_; }
  const DofMap& dofs() const { return dofs_; }
  const Assembler& assembler() const { return assembler_; }
  const std::vector<SectionCouple>& couples() const { return couples_; }
  const std::vector<NodalLoad>& nodal_loads() const { return nodal_loads_; }
  const std::vector<ActiveMoment>& active_moments() const { return active_moments_; }
  /// Reference geometry of element e (Gauss-point gradients, volumes).
  const hex8::Geometry& geometry(Index e) const { return geometry_[e]; }
  /// Lumped nodal masses Σ_e ∫ ρ N_a dV [kg] (the row sums of the consistent mass).
  const VecX& nodal_masses() const { return nodal_masses_; }
  Scalar total_mass() const { return nodal_masses_.sum(); }

  /// Consistent mass M = ∫ ρ Nᵀ N dV on the free DOFs, into `mass` (a copy of
  /// assembler().pattern()).
  void assemble_mass(SparseMatrix& mass) const;
  /// M v on every node (N×3) for a full velocity field (N×3): the nodal momenta [kg·m/s].
  NodeArray mass_times(const NodeArray& velocity) const;

  /// Residual r = f_int(u) + f_a(u) − f_ext(u) on the free DOFs (f_a the active moments'
  /// forces) (size num_free) and, if
  /// `tangent` is given (a copy of assembler().pattern()), ∂r/∂u there.
  /// `buffers`, if given, are used for the scratch (no allocation once they are sized).
  Evaluation evaluate(const NodeArray& displacement, const LoadState& loads, VecX& residual,
                      SparseMatrix* tangent, EvaluationBuffers* buffers = nullptr) const;

  /// Nodal forces f_int − f_ext on every node (N×3) [N]; at the constrained DOFs of an
  /// equilibrium state this is the reaction, the force the supports exert on the body.
  NodeArray nodal_residual(const NodeArray& displacement, const LoadState& loads) const;

  /// External nodal forces f_ext at `displacement` (N×3) [N].
  NodeArray external_forces(const NodeArray& displacement, const LoadState& loads) const;
  /// As external_forces(), into buffers.external_forces.
  void external_forces(const NodeArray& displacement, const LoadState& loads, EvaluationBuffers& buffers) const;

  /// Nodal forces f_a of the active moments on the internal side of the balance (N×3)
  /// [N]: the muscles' work on the body over an increment du is −f_a · du.
  NodeArray active_forces(const NodeArray& displacement, const LoadState& loads) const;
  /// As active_forces(), into `forces` (no allocation once it is sized).
  void active_forces(const NodeArray& displacement, const LoadState& loads, NodeArray& forces) const;

  /// Green strain E and Cauchy stress σ = F S Fᵀ / J of each element at its mean
  /// deformation gradient F̄ (the stabilized element's stress point), as E×6 Voigt
  /// arrays (xx yy zz xy yz zx) into `green` and `cauchy` [-], [Pa]. InputError if an
  /// element is inverted.
  void element_strain_stress(const NodeArray& displacement, Eigen::Matrix<Scalar, Eigen::Dynamic, 6, Eigen::RowMajor>& green,
                             Eigen::Matrix<Scalar, Eigen::Dynamic, 6, Eigen::RowMajor>& cauchy) const;
  /// The von Mises stress √(3 J₂) of each element's Cauchy stress (element_strain_stress())
  /// [Pa]: one number a field for the 3D views.
  VecX element_von_mises(const NodeArray& displacement) const;

  /// Full displacement (N×3) from the free DOF vector, with the constrained DOFs
  /// taken from loads.prescribed_displacement (zero if that is empty).
  NodeArray displacement_from_free(const VecX& free, const LoadState& loads) const;
  /// As displacement_from_free(), into `displacement` (resized only if needed).
  void displacement_from_free(const VecX& free, const LoadState& loads, NodeArray& displacement) const;
  VecX free_from_displacement(const NodeArray& displacement) const;

private:
  template <class Law, class Fn>
  Index for_each_element_result(const Law& law, const NodeArray& u, const LoadState& loads, Fn&& fn) const;
  void check(const LoadState& loads) const;
  Mat83 element_displacement(const NodeArray& u, Index e) const;

  HexMesh mesh_;
  Material material_;
  ElementTechnology technology_;
  DofMap dofs_;
  std::vector<SectionCouple> couples_;
  std::vector<NodalLoad> nodal_loads_;
  std::vector<ActiveMoment> active_moments_;
  Assembler assembler_;
  std::vector<hex8::Geometry> geometry_;
  std::vector<Scalar> phi_;  // stabilization parameter per element
  std::vector<Eigen::Matrix<Scalar, 8, 8>> element_masses_;  // scalar consistent mass per element
  VecX nodal_masses_;
};

}  // namespace elastoslide
