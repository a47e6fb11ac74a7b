#include <algorithm>
#include <cmath>

#include "elastoslide/error.hpp"
#include "elastoslide/model/simulation.hpp"

// Simulation's checkpoints (state(), restore()) and its outputs (snapshot(), snapshot_at()).

namespace elastoslide {

SimulationState Simulation::state() const {
  static const std::vector<Scalar> none;
  return {time_, controller_.next(), rotation_angle_, u_, v_, a_, drift_, energy_, initial_,
          floor_ ? floor_->evaluated_normals() : none,
          forces_, friction_, factored_, previous_};
}

void Simulation::restore(const SimulationState& s) {
  const Index n = model_->dofs().num_free();
  require(s.u.size() == n && s.v.size() == n && s.a.size() == n && s.drift.size() == n,
          "the checkpoint is for a model with " + std::to_string(s.u.size()) + " free DOFs, this one has " +
              std::to_string(n));
  require(std::isfinite(s.time) && s.step_size > 0, "the checkpoint has an invalid time or step size");
  const TangentPoint& p = s.factored;
  if (p.step_size > 0) {
    require(p.u.size() == n && p.v.size() == n && std::isfinite(p.load_time),
            "the checkpoint's factored tangent point is malformed");
    // Factor the tangent the run held, with what its contact terms depended on then (the
    // normal forces of "reaction" mode are set from the state below).
    if (floor_) floor_->restore_tangent_point(p.contact, p.mass_scale);
    else require(p.contact.drag.empty(), "the checkpoint's friction iterates are malformed");
    require(p.obstacles.empty() || p.obstacles.size() == obstacles_.size(),
            "the checkpoint's factored tangent point is for " + std::to_string(p.obstacles.size()) +
                " obstacles, the run has " + std::to_string(obstacles_.size()));
    for (std::size_t k = 0; k < p.obstacles.size(); ++k)
      contacts_[k + (floor_ ? 1 : 0)]->restore_tangent_point(p.obstacles[k], p.mass_scale);
    VecX residual;
    const bool admissible = evaluate(p.u, p.v, loads_at(p.load_time), residual, &tangent_, p.tangent_scale,
                                     p.velocity_scale, nullptr);
    for (const auto& c : contacts_) c->end_step();
    require(admissible, "the checkpoint's factored tangent point inverts an element");
    add_mass(tangent_, p.mass_scale);
    solver_->factorize(tangent_);
  }
  factored_ = p;
  time_ = s.time;
  controller_.set_next(s.step_size);
  stall_ = StallWatch{};
  rotation_angle_ = s.rotation;
  u_ = s.u;
  v_ = s.v;
  a_ = s.a;
  drift_ = s.drift;
  steps_.clear();
  const LoadState loads = loads_at(time_);
  const bool reaction = floor_ && floor_->uses_reactions();
  if (reaction) {
    if (s.force_normal.empty()) floor_->update_reactions(u_, a_, loads);  // without them: the state's own
    else floor_->set_reactions(s.force_normal);
  }
  for (const auto& c : contacts_) c->set_state(u_, loads, time_);  // the state's samples and normal forces: functions of it
  if (!evaluate(u_, v_, loads, forces_, nullptr, 1, 0, &friction_))
    throw InputError("the checkpoint's displacement inverts an element");
  // The evaluation above is still needed (admissibility, N_a, the contact damping); the
  // run's own F_n and f_C, where held, replace its forces so that HHT continues exactly.
  if (s.forces.size() > 0 || s.friction.size() > 0) {
    require(s.forces.size() == n && s.friction.size() == n && s.forces.allFinite() && s.friction.allFinite(),
            "the checkpoint's forces are malformed");
    forces_ = s.forces;
    friction_ = s.friction;
  }
  if (reaction) floor_->update_reactions(u_, a_, loads);  // for the next step, as accept() does
  f_ext_ = model_->external_forces(model_->displacement_from_free(u_, loads), loads);
  f_active_ = model_->active_forces(model_->displacement_from_free(u_, loads), loads);
  energy_ = s.energy;
  initial_ = s.initial;
  const StepStart& q = s.previous;
  if (q.u.size() > 0) {
    require(q.u.size() == n && q.v.size() == n && q.friction.size() == n &&
                q.normal.size() == (floor_ ? floor_->zone().nodes().size() : 0) && std::isfinite(q.time) &&
                q.time < s.time && q.u.allFinite() && q.v.allFinite() && q.friction.allFinite(),
            "the checkpoint's step start is malformed");
  }
  previous_ = q;
  timings_ = RunTimings{};
}

void Simulation::state_normals(std::vector<Scalar>& out) const {
  if (floor_) floor_->normal_forces(out);
  else out.clear();
}

Snapshot Simulation::snapshot() const {
  std::vector<Scalar> normal;
  state_normals(normal);
  return snapshot_of(time_, u_, v_, friction_, normal, energy_, rotation_angle_);
}

Snapshot Simulation::snapshot_at(Scalar t) const {
  const Scalar slack = 1e-12 * std::max(Scalar(1), std::abs(time_));
  if (std::abs(t - time_) <= slack) {
    Snapshot s = snapshot();
    s.time = t;
    return s;
  }
  const StepStart& p = previous_;
  require(std::isfinite(t) && p.u.size() > 0 && t >= p.time - slack && t <= time_,
          "snapshot_at(" + six_digits(t) + " s): outside the last step" +
              (p.u.size() > 0 ? ", [" + six_digits(p.time) + ", " + six_digits(time_) + "] s" : " (none taken since the start or restore)"));
  // Cubic Hermite on [t0, t1] in θ = (t − t0)/h: u(θ) = h00 u0 + h10 h v0 + h01 u1 + h11 h v1.
  const Scalar h = time_ - p.time, th = std::clamp((t - p.time) / h, Scalar(0), Scalar(1));
  const Scalar t2 = th * th, t3 = t2 * th;
  const Scalar h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + th, h01 = 3 * t2 - 2 * t3, h11 = t3 - t2;
  const Scalar d00 = 6 * (t2 - th), d10 = 3 * t2 - 4 * th + 1, d11 = 3 * t2 - 2 * th;  // d/dθ; d01 = −d00
  const VecX u = h00 * p.u + (h10 * h) * p.v + h01 * u_ + (h11 * h) * v_;
  const VecX v = (d00 / h) * (p.u - u_) + d10 * p.v + d11 * v_;
  const VecX friction = (1 - th) * p.friction + th * friction_;
  std::vector<Scalar> normal;
  state_normals(normal);
  for (std::size_t c = 0; c < normal.size(); ++c) normal[c] = (1 - th) * p.normal[c] + th * normal[c];
  const auto blend = [th](Scalar a, Scalar b) { return (1 - th) * a + th * b; };
  const Energies& e0 = p.energy;
  const Energies energy{blend(e0.kinetic, energy_.kinetic), blend(e0.strain, energy_.strain),
                        blend(e0.external_work, energy_.external_work),
                        blend(e0.friction_dissipation, energy_.friction_dissipation),
                        blend(e0.numerical, energy_.numerical), blend(e0.active_work, energy_.active_work)};
  return snapshot_of(t, u, v, friction, normal, energy, blend(p.rotation, rotation_angle_));
}

Snapshot Simulation::snapshot_of(Scalar time, const VecX& u, const VecX& v, const VecX& friction,
                                 const std::vector<Scalar>& normal, const Energies& energy, Scalar rotation) const {
  Snapshot s;
  const LoadState none;
  s.time = time;
  s.displacement = model_->displacement_from_free(u, none);
  s.velocity = model_->displacement_from_free(v, none);
  const VecX& m = model_->nodal_masses();
  const Scalar total = model_->total_mass();
  const NodeArray x = model_->mesh().nodes + s.displacement;
  s.com = (x.transpose() * m) / total;
  s.com_velocity = (s.velocity.transpose() * m) / total;
  const NodeArray p = model_->mass_times(s.velocity);
  s.angular_momentum.setZero();
  for (Index a = 0; a < x.rows(); ++a) s.angular_momentum += (x.row(a).transpose() - s.com).cross(p.row(a).transpose());
  s.energy = energy;
  s.rotation = rotation;
  if (floor_) floor_->outputs(s.displacement, v, friction, normal, s);
  s.obstacles.resize(obstacles_.size());
  for (std::size_t k = 0; k < obstacles_.size(); ++k) obstacles_[k]->outputs(s.displacement, v, s.obstacles[k]);
  return s;
}

}  // namespace elastoslide
