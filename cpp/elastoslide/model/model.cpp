#include "elastoslide/model/model.hpp"

#include <atomic>

#include "elastoslide/element/hex8_mass.hpp"
#include "elastoslide/error.hpp"

namespace elastoslide {

namespace {

std::vector<std::vector<Index>> coupled_groups(const std::vector<SectionCouple>& couples) {
  std::vector<std::vector<Index>> groups;
  for (const SectionCouple& c : couples)
    if (c.follower()) groups.push_back(c.nodes());
  return groups;
}

}  // namespace

Model::Model(HexMesh mesh, Material material, ElementTechnology technology, std::vector<NodeComponent> constrained,
             std::vector<SectionCouple> couples, std::vector<NodalLoad> nodal_loads,
             std::vector<ActiveMoment> active_moments)
    : mesh_(std::move(mesh)),
      material_(std::move(material)),
      technology_(technology),
      dofs_(mesh_.num_nodes(), constrained),
      couples_(std::move(couples)),
      nodal_loads_(std::move(nodal_loads)),
      active_moments_(std::move(active_moments)),
      assembler_(mesh_, dofs_, coupled_groups(couples_)) {
  const Index ne = mesh_.num_elements();
  for (const NodalLoad& load : nodal_loads_)
    for (Index n : load.nodes)
      require(n >= 0 && n < mesh_.num_nodes(), "a nodal load names node " + std::to_string(n) + ", not in the mesh");
  geometry_.resize(ne);
  phi_.resize(ne);
  element_masses_.resize(ne);
  nodal_masses_ = VecX::Zero(mesh_.num_nodes());
  const Scalar density = constants_of(material_).density;
  for (Index e = 0; e < ne; ++e) {
    geometry_[e] = hex8::geometry(mesh_.element_nodes(e));
    phi_[e] = stabilization_parameter(geometry_[e], constants_of(material_).poisson);
    element_masses_[e] = consistent_mass(geometry_[e], density);
    for (int a = 0; a < 8; ++a) nodal_masses_[mesh_.elements(e, a)] += element_masses_[e].row(a).sum();
  }
}

Mat83 Model::element_displacement(const NodeArray& u, Index e) const {
  Mat83 ue;
  for (int a = 0; a < 8; ++a) ue.row(a) = u.row(mesh_.elements(e, a));
  return ue;
}

// Messages are built only on failure: no allocation on the repeated path.
void Model::check(const LoadState& loads) const {
  if (loads.couple_moments.size() != couples_.size())
    throw InputError("expected " + std::to_string(couples_.size()) + " couple moments, got " +
                     std::to_string(loads.couple_moments.size()));
  if (!loads.nodal_load_factors.empty() && loads.nodal_load_factors.size() != nodal_loads_.size())
    throw InputError("expected " + std::to_string(nodal_loads_.size()) + " nodal load factors, got " +
                     std::to_string(loads.nodal_load_factors.size()));
  if (!loads.active_moments.empty() && loads.active_moments.size() != active_moments_.size())
    throw InputError("expected " + std::to_string(active_moments_.size()) + " active moment samples, got " +
                     std::to_string(loads.active_moments.size()));
  for (std::size_t k = 0; k < loads.active_moments.size(); ++k)
    if (loads.active_moments[k].size() != active_moments_[k].stations().size())
      throw InputError("active moment " + std::to_string(k) + " needs " +
                       std::to_string(active_moments_[k].stations().size()) + " station values, got " +
                       std::to_string(loads.active_moments[k].size()));
}

// Calls fn(element) with element(e, ElementOutput) evaluating element e, the elastic
// element with the active moments' fibre stress (in parallel, colour by colour, when fn
// hands it to the assembler); returns the lowest-numbered inadmissible element, or −1.
template <class Law, class Fn>
Index Model::for_each_element_result(const Law& law, const NodeArray& u, const LoadState& loads, Fn&& fn) const {
  const Law stab = law.with_constants(stabilization_constants(law.constants()));
  const Index none = mesh_.num_elements();
  std::atomic<Index> first_bad{none};
  auto element = [&](Index e, const ElementOutput& out) {
    const Mat83 ue = element_displacement(u, e);
    FibreStress sigma{};
    for (std::size_t k = 0; k < loads.active_moments.size(); ++k)
      active_moments_[k].add_fibre_stress(e, loads.active_moments[k], sigma);
    const FibreStress* fibre = loads.active_moments.empty() ? nullptr : &sigma;
    const bool good = technology_ == ElementTechnology::plain
                          ? plain_element(law, geometry_[e], ue, out, fibre)
                          : stabilized_element(law, stab, phi_[e], geometry_[e], ue, out, fibre);
    if (!good)
      for (Index seen = first_bad.load(std::memory_order_relaxed);
           e < seen && !first_bad.compare_exchange_weak(seen, e, std::memory_order_relaxed);) {
      }
  };
  fn(element);
  const Index bad = first_bad.load();
  return bad == none ? -1 : bad;
}

NodeArray Model::external_forces(const NodeArray& displacement, const LoadState& loads) const {
  EvaluationBuffers buffers;
  external_forces(displacement, loads, buffers);
  return std::move(buffers.external_forces);
}

void Model::external_forces(const NodeArray& displacement, const LoadState& loads, EvaluationBuffers& buffers) const {
  check(loads);
  NodeArray& f = buffers.external_forces;
  f.noalias() = nodal_masses_ * loads.body_acceleration.transpose();
  for (std::size_t k = 0; k < nodal_loads_.size(); ++k) {
    const Scalar factor = loads.nodal_load_factors.empty() ? 1.0 : loads.nodal_load_factors[k];
    for (Index n : nodal_loads_[k].nodes) f.row(n) += factor * nodal_loads_[k].force.transpose();
  }
  if (!couples_.empty()) {
    buffers.positions = mesh_.nodes + displacement;
    for (std::size_t c = 0; c < couples_.size(); ++c)
      couples_[c].add_forces(buffers.positions, loads.couple_moments[c], f);
  }
}

Evaluation Model::evaluate(const NodeArray& displacement, const LoadState& loads, VecX& residual,
                           SparseMatrix* tangent, EvaluationBuffers* buffers) const {
  EvaluationBuffers local;
  EvaluationBuffers& buf = buffers ? *buffers : local;
  std::vector<Scalar>& energy = buf.element_energy;
  energy.resize(mesh_.num_elements());
  Evaluation out;
  check(loads);
  out.inverted_element = std::visit(
      [&](const auto& law) {
        return for_each_element_result(law, displacement, loads, [&](auto&& element) {
          // The kernels add into the assembler's zeroed element buffers.
          if (tangent)
            assembler_.assemble([&](Index e, Vec24& f, Mat24& k) { element(e, ElementOutput(energy[e] = 0, f, &k)); },
                                *tangent, residual, true);
          else
            assembler_.assemble_vector([&](Index e, Vec24& f) { element(e, ElementOutput(energy[e] = 0, f, nullptr)); },
                                       residual);
        });
      },
      material_);
  for (Scalar w : energy) out.strain_energy += w;

  external_forces(displacement, loads, buf);
  const NodeArray& f_ext = buf.external_forces;
  for (Index n = 0; n < mesh_.num_nodes(); ++n)
    for (int i = 0; i < 3; ++i) {
      const Index eq = dofs_.equation(n, i);
      if (eq >= 0) residual[eq] -= f_ext(n, i);
    }
  if (tangent) {
    // buf.positions: x = X + u, set by external_forces() whenever there are couples.
    for (std::size_t c = 0; c < couples_.size(); ++c)
      couples_[c].for_each_load_stiffness(buf.positions, loads.couple_moments[c], [&](Index a, int i, Index b, int j, Scalar v) {
        const Index row = dofs_.equation(a, i), col = dofs_.equation(b, j);
        if (row >= 0 && col >= 0) tangent->valuePtr()[assembler_.find_slot(row, col)] -= v;
      });
  }
  return out;
}

NodeArray Model::nodal_residual(const NodeArray& displacement, const LoadState& loads) const {
  NodeArray r = -external_forces(displacement, loads);
  std::visit(
      [&](const auto& law) {
        for_each_element_result(law, displacement, loads, [&](auto&& element) {
          // Serial: runs once per load step, for reactions.
          for (Index e = 0; e < mesh_.num_elements(); ++e) {
            ElementResult res;
            element(e, ElementOutput(res, false));
            for (int a = 0; a < 8; ++a) r.row(mesh_.elements(e, a)) += res.force.segment<3>(3 * a).transpose();
          }
        });
      },
      material_);
  return r;
}

NodeArray Model::active_forces(const NodeArray& displacement, const LoadState& loads) const {
  NodeArray f;
  active_forces(displacement, loads, f);
  return f;
}

void Model::active_forces(const NodeArray& displacement, const LoadState& loads, NodeArray& f) const {
  check(loads);
  f.setZero(mesh_.num_nodes(), 3);
  for (std::size_t k = 0; k < loads.active_moments.size(); ++k)
    for (Index e = 0; e < mesh_.num_elements(); ++e) {
      Vec24 fe = Vec24::Zero();
      active_moments_[k].add_element(e, geometry_[e], element_displacement(displacement, e), loads.active_moments[k],
                                     fe);
      for (int a = 0; a < 8; ++a) f.row(mesh_.elements(e, a)) += fe.segment<3>(3 * a).transpose();
    }
}

void Model::element_strain_stress(const NodeArray& displacement,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 6, Eigen::RowMajor>& green,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 6, Eigen::RowMajor>& cauchy) const {
  const Index ne = mesh_.num_elements();
  green.resize(ne, 6);
  cauchy.resize(ne, 6);
  std::visit(
      [&](const auto& law) {
        for (Index e = 0; e < ne; ++e) {
          const Mat3 h = element_displacement(displacement, e).transpose() * geometry_[e].mean_grad();
          Mat3 f, strain;
          const bool admissible = point_kinematics(h, f, strain);
          const Scalar j = f.determinant();
          require(admissible, "element " + std::to_string(e) + " is inverted (det F = " + std::to_string(j) + ")");
          Mat3 s;
          Mat6 c;
          require(law.stress_tangent(strain, s, c), "element " + std::to_string(e) + " has an inadmissible strain");
          green.row(e) = to_voigt(strain).transpose();
          cauchy.row(e) = to_voigt(f * s * f.transpose() / j).transpose();
        }
      },
      material_);
}

VecX Model::element_von_mises(const NodeArray& displacement) const {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 6, Eigen::RowMajor> green, cauchy;
  element_strain_stress(displacement, green, cauchy);
  VecX out(cauchy.rows());
  for (Index e = 0; e < cauchy.rows(); ++e) {
    const auto& s = cauchy.row(e);  // xx yy zz xy yz zx
    out[e] = std::sqrt(0.5 * ((s[0] - s[1]) * (s[0] - s[1]) + (s[1] - s[2]) * (s[1] - s[2]) +
                              (s[2] - s[0]) * (s[2] - s[0])) +
                       3 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]));
  }
  return out;
}

void Model::assemble_mass(SparseMatrix& mass) const {
  VecX unused;
  assembler_.assemble(
      [&](Index e, Vec24&, Mat24& k) {
        for (int a = 0; a < 8; ++a)
          for (int b = 0; b < 8; ++b) k.block<3, 3>(3 * a, 3 * b).diagonal().setConstant(element_masses_[e](a, b));
      },
      mass, unused);
}

NodeArray Model::mass_times(const NodeArray& velocity) const {
  NodeArray p = NodeArray::Zero(mesh_.num_nodes(), 3);
  for (Index e = 0; e < mesh_.num_elements(); ++e)
    for (int a = 0; a < 8; ++a)
      for (int b = 0; b < 8; ++b) p.row(mesh_.elements(e, a)) += element_masses_[e](a, b) * velocity.row(mesh_.elements(e, b));
  return p;
}

NodeArray Model::displacement_from_free(const VecX& free, const LoadState& loads) const {
  NodeArray u;
  displacement_from_free(free, loads, u);
  return u;
}

void Model::displacement_from_free(const VecX& free, const LoadState& loads, NodeArray& u) const {
  if (free.size() != dofs_.num_free())  // the message is built only on failure: no allocation
    throw InputError("expected " + std::to_string(dofs_.num_free()) + " free DOF values, got " +
                     std::to_string(free.size()));
  u.setZero(mesh_.num_nodes(), 3);
  // Row-major N×3: global dof 3·node + component is the linear index.
  const std::vector<Index>& global = dofs_.free_to_global();
  for (Index k = 0; k < free.size(); ++k) u.data()[global[k]] = free[k];
  if (loads.prescribed_displacement.size() == 0) return;
  require(loads.prescribed_displacement.rows() == mesh_.num_nodes(),
          "the prescribed displacement must have one row per node (" + std::to_string(mesh_.num_nodes()) + "), got " +
              std::to_string(loads.prescribed_displacement.rows()));
  for (Index dof : dofs_.constrained_dofs()) u(dof / 3, dof % 3) = loads.prescribed_displacement(dof / 3, dof % 3);
}

VecX Model::free_from_displacement(const NodeArray& displacement) const {
  return dofs_.restrict(Eigen::Map<const VecX>(displacement.data(), displacement.size()));
}

}  // namespace elastoslide
