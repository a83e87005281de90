#include "sim/engine/simulation.hpp"

#include <algorithm>

#include "sim/integrate/velocity_verlet.hpp"

namespace granbeam {

Simulation::Simulation(State state, EffectList effects, double skin)
    : state_(std::move(state)), effects_(std::move(effects)) {
  ws_.neighbors = NeighborList(skin);
  ws_.has_neighbors = std::any_of(effects_.begin(), effects_.end(),
                                  [](const auto& e) { return e->needs_pair_list(); });
  for (const auto& e : effects_)
    if (auto* f = dynamic_cast<StepFusion*>(e.get())) fused_.push_back(f);
  auto* first = effects_.empty() ? nullptr : dynamic_cast<StepFusion*>(effects_.front().get());
  first_assigns_ = first && first->can_assign_particle_forces();
  if (first_assigns_) first->assign_particle_forces(true);
  radii_change_ = std::any_of(effects_.begin(), effects_.end(),
                              [](const auto& e) { return e->changes_radii(); });
}

std::vector<StabilityLimit> Simulation::stability_limits() const {
  std::vector<StabilityLimit> all;
  for (const auto& e : effects_) {
    auto l = e->stability_limits(state_);
    all.insert(all.end(), l.begin(), l.end());
  }
  return all;
}

void Simulation::initialize(std::optional<double> user_dt, bool dt_override) {
  settle();
  dt_choice_ = choose_time_step(stability_limits(), user_dt, dt_override);
  state_.dt = dt_choice_.dt;
  rebuild_if_needed(true);
  compute_forces();
}

void Simulation::initialize_from_checkpoint(double dt) {
  settle();
  dt_choice_ = TimeStepChoice{dt, {}, false};
  for (const StabilityLimit& l : stability_limits())
    if (dt_choice_.limiting.effect.empty() || l.dt_max < dt_choice_.limiting.dt_max)
      dt_choice_.limiting = l;
  state_.dt = dt;
  rebuild_if_needed(true);
}

void Simulation::rebuild_if_needed(bool force, double motion) {
  double travel = 0.0;
  for (const auto& e : effects_) travel = std::max(travel, e->boundary_travel(state_));
  if (!force) {
    // Without a pair list the wall lists still follow particle motion and wall travel.
    const bool stale = motion >= 0.0 ? ws_.neighbors.needs_rebuild_for(motion, travel)
                                     : ws_.neighbors.needs_rebuild(state_.particles, travel);
    if (!stale) return;
  }
  if (ws_.has_neighbors)
    ws_.neighbors.build(state_.particles);
  else
    ws_.neighbors.build_reference_only(state_.particles);
  for (const auto& e : effects_) e->on_rebuild(state_, ws_);
}

void Simulation::compute_forces() {
  ParticleArrays& p = state_.particles;
  const long long n = static_cast<long long>(p.size());
  // The first effect may set the particles' forces itself (StepFusion::can_assign_particle_forces).
  if (!first_assigns_) {
#pragma omp parallel for schedule(static)
    for (long long i = 0; i < n; ++i) p.force[i] = Vec3{}, p.torque[i] = Vec3{};
  }
  std::fill(state_.membrane.force.begin(), state_.membrane.force.end(), Vec3{});
  for (const auto& e : effects_) e->add_forces(state_, ws_);
}

void Simulation::set_deferred_kicks(bool on) {
  defer_kicks_ = on;
  if (!on) settle();
}

void Simulation::sync(bool may_change) {
  if (kick_pending_) {
    kick_pending_ = false;
    half_kick(state_.particles, state_.dt);
  }
  for (const auto& e : effects_) e->sync_state(state_, may_change);
}

void Simulation::step() {
  const double dt = state_.dt;
  ParticleArrays& p = state_.particles;
  double motion = -1.0;
  // The last step's second half kick, when pending, is done by the same pass as this one's first.
  const bool twice = kick_pending_;
  kick_pending_ = false;
  if (radii_change_) {
    twice ? kick_drift<2>(p, dt) : kick_drift(p, dt);
  } else {
    // Radii stay as they are until the forces: the drift also measures the motion since the
    // last neighbour build and writes the position rows an effect asks for (one pass).
    DriftTracking t;
    t.position_ref = &ws_.neighbors.position_at_build();
    t.radius_ref = &ws_.neighbors.radius_at_build();
    for (StepFusion* f : fused_)
      if ((t.rows = f->position_rows(p.size()))) break;
    for (const StepFusion* f : fused_) {
      const MotionReference r = f->motion_reference();
      if (r.position && r.radius) {
        t.position_ref2 = r.position, t.radius_ref2 = r.radius;
        break;
      }
    }
    twice ? kick_drift_tracked<2>(p, dt, t) : kick_drift_tracked(p, dt, t);
    motion = t.motion;
    ws_.motion_since_reference = t.motion2;
  }
  kick_drift(state_.membrane, dt);
  // Forces below belong to the end of the step (time-dependent loads such as the pressure ramp).
  state_.time += dt;
  for (const auto& e : effects_) e->advance(state_, dt);
  rebuild_if_needed(false, motion);
  compute_forces();
  ws_.motion_since_reference = -1.0;  // measured for this step's forces only
  if (defer_kicks_)
    kick_pending_ = true;
  else
    half_kick(p, dt);
  half_kick(state_.membrane, dt);
  ++state_.step;
}

double Simulation::kinetic_energy() const {
  settle();
  const ParticleArrays& p = state_.particles;
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass[i] * norm2(p.velocity[i]) +
         0.5 * norm2(p.angular_velocity[i]) / p.inv_inertia[i];
  return e;
}

double Simulation::potential_energy() const {
  settle();
  double e = 0.0;
  for (const auto& ef : effects_) e += ef->potential_energy(state_, ws_);
  return e;
}

std::vector<Observable> Simulation::observables() const {
  settle();
  std::vector<Observable> out{{"kinetic_energy", "J", {kinetic_energy()}}};
  for (const auto& e : effects_) {
    auto o = e->observables(state_);
    out.insert(out.end(), o.begin(), o.end());
  }
  return out;
}

std::size_t Simulation::tangential_history_bytes() const {
  std::size_t b = state_.pair_history.bytes();
  for (const auto& h : state_.plane_history) b += h.bytes();
  for (const auto& h : state_.cylinder_history) b += h.bytes();
  return b;
}

}  // namespace granbeam
