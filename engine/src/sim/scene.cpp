// Scene set-up: definitions checked once, particles added, model constants computed.
#include "scc/sim/scene.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>

#include "scc/core/error.hpp"
#include "scene_impl.hpp"

namespace scc {

namespace {
void check_positive(const std::string& key, double v) {
  if (!(std::isfinite(v) && v > 0)) throw ConfigError(expected(key, "> 0", v));
}
}  // namespace

SCC_PARAM_REGISTRY_DEFINE(SceneDef, SCC_SCENE_PARAMETERS)

Scene::Scene(const SceneDef& d) : impl_(std::make_unique<Impl>()) {
  check_parameters(d);  // each against its declared range (SCC_SCENE_PARAMETERS)
  if (d.dt_min > d.dt_max) throw ConfigError(expected("dt_min", "<= dt_max", d.dt_min));
  for (int k = 0; k < 3; ++k)
    if (d.periodic[k] && !(d.periodic_hi[k] > d.periodic_lo[k] + 3 * d.re_laplacian * d.spacing))
      throw ConfigError(expected(std::string("periodic.") + "xyz"[k] + " length", "> 3 re_laplacian l0 = " +
                                     std::to_string(3 * d.re_laplacian * d.spacing) + " m",
                                 d.periodic_hi[k] - d.periodic_lo[k]));
  if (d.dim == 2 && d.periodic[2]) throw ConfigError("periodic.z: not available in a 2D scene");
  impl_->def = d;
  // One solver and one set of settings per system.
  auto settings = [&](const std::string& kind, double tolerance) {
    solver::Settings st;
    st.kind = kind;
    st.preconditioner = d.preconditioner;
    st.tolerance = tolerance > 0 ? tolerance : d.solver_tolerance;
    st.max_iterations = d.solver_max_iterations;
    st.amg_reuse = d.amg_reuse;
    return st;
  };
  impl_->pressure_solver = solver::make_solver(settings(d.pressure_solver, d.pressure_tolerance));
  impl_->viscosity_solver = solver::make_solver(settings(d.viscosity_solver, d.viscosity_tolerance));
  // Picard passes on the viscosity: the solves before the last at their own (looser) tolerance.
  if (d.viscosity_passes > 1 && d.viscosity_pass_tolerance > 0)
    impl_->viscosity_solver_pass = solver::make_solver(settings(d.viscosity_solver, d.viscosity_pass_tolerance));
  for (int k = 0; k < 3; ++k) impl_->domain.periodic[k] = d.periodic[k];
  impl_->domain.lo = d.periodic_lo;
  impl_->domain.hi = d.periodic_hi;
}

Scene::~Scene() = default;

const SceneDef& Scene::def() const { return impl_->def; }

void Scene::Impl::check_not_running(const char* what) const {
  if (running)
    throw ConfigError(std::string(what) + ": not allowed while a run is going; change the scene between scene:run calls");
}

void Scene::Impl::check_not_initialized(const char* what) const {
  if (initialized) throw ConfigError(std::string(what) + ": the scene has already started running; add everything before the first step");
}

int Scene::add_material(const MaterialDef& m) {
  impl_->check_not_initialized("material");
  if (m.name.empty()) throw ConfigError("material.name: expected a non-empty string");
  if (material_id(m.name) >= 0) throw ConfigError("material.name: '" + m.name + "' is already defined");
  // Outside this range a density is a unit error or junk (5e-324 made 1/rho infinite: a NaN solve).
  if (!(m.density >= 0.01 && m.density <= 1e5))
    throw ConfigError(expected("material.density", "in [0.01, 1e5] kg/m^3", m.density));
  rheology::validate(m.law, "material");
  impl_->materials.push_back(m);
  return static_cast<int>(impl_->materials.size()) - 1;
}

int Scene::material_id(const std::string& name) const {
  for (std::size_t i = 0; i < impl_->materials.size(); ++i)
    if (impl_->materials[i].name == name) return static_cast<int>(i);
  return -1;
}

int Scene::add_wall(const WallDef& w, const BoundaryParticles& bp) {
  impl_->check_not_initialized("walls");
  if (w.name.empty()) throw ConfigError("wall.name: expected a non-empty string");
  if (wall_id(w.name) >= 0) throw ConfigError("wall.name: '" + w.name + "' is already defined");
  if (!(w.slip_viscosity >= 0)) throw ConfigError(expected("slip.eta_s", ">= 0", w.slip_viscosity));
  if (!(w.slip_yield >= 0)) throw ConfigError(expected("slip.tau_sy", ">= 0", w.slip_yield));
  if (!(w.contact >= 0 && w.contact <= 2 * impl_->def.spacing))
    throw ConfigError(expected("wall '" + w.name + "': contact distance", "in [0, 2 l0]", w.contact));
  for (std::size_t k = 0; k < w.bars.size(); ++k) {
    const RebarAxis& b = w.bars[k];
    const std::string what = "wall '" + w.name + "': bar " + std::to_string(k + 1);
    if (!b.a.allFinite() || !b.b.allFinite()) throw ConfigError(what + ": an axis end point is not finite");
    if (!((b.b - b.a).norm() > 0)) throw ConfigError(what + ": the axis end points coincide (a = b)");
    if (!(b.radius > 0) || !std::isfinite(b.radius)) throw ConfigError(expected(what + ": radius", "> 0 m", b.radius));
  }
  const std::size_t n = bp.position.size();
  if (bp.normal.size() != n || bp.layer.size() != n)
    throw ConfigError("wall '" + w.name + "': position, normal and layer arrays differ in length");
  if (n == 0) throw ConfigError("wall '" + w.name + "': no boundary particles (is the geometry smaller than the spacing?)");
  for (std::size_t k = 0; k < n; ++k)
    if (!bp.position[k].allFinite()) throw ConfigError("wall '" + w.name + "': a particle position is not finite");
  Particles& p = impl_->p;
  const std::size_t first = p.append(n);
  WallState ws;
  ws.def = w;
  const int id = static_cast<int>(impl_->walls.size());
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = first + k;
    p.position[i] = bp.position[k];
    if (impl_->def.dim == 2) p.position[i].z() = 0;
    p.normal[i] = bp.normal[k];
    p.layer[i] = std::max<std::int8_t>(1, bp.layer[k]);
    p.kind[i] = p.layer[i] == 1 ? ParticleKind::wall : ParticleKind::dummy;
    p.wall[i] = id;
    ws.members.push_back(static_cast<std::int32_t>(i));
    ws.initial.push_back(p.position[i]);
  }
  impl_->walls.push_back(std::move(ws));
  return id;
}

int Scene::wall_id(const std::string& name) const {
  for (std::size_t i = 0; i < impl_->walls.size(); ++i)
    if (impl_->walls[i].def.name == name) return static_cast<int>(i);
  return -1;
}

void Scene::set_wall_motion(int wall, WallMotion motion) {
  impl_->check_not_initialized("moving_wall");
  if (wall < 0 || wall >= static_cast<int>(impl_->walls.size()))
    throw ConfigError(expected("moving_wall: wall id", "an existing wall", wall));
  impl_->walls[wall].motion = std::move(motion);
}

int Scene::add_rebar_restraint(const RebarRestraintDef& r) {
  impl_->check_not_initialized("rebars");
  rheology::validate(r.law, "restraint");
  if (r.bars.empty()) throw ConfigError("restraint: no bars given");
  if (r.wall < -1 || r.wall >= static_cast<int>(impl_->walls.size()))
    throw ConfigError(expected("restraint.wall", "an existing wall id or -1", r.wall));
  for (const auto& b : r.bars) {
    check_positive("restraint: bar radius", b.radius);
    if (!b.a.allFinite() || !b.b.allFinite() || (b.b - b.a).norm() == 0)
      throw ConfigError("restraint: a bar axis has coincident or non-finite end points");
    if (!(r.reach > b.radius)) throw ConfigError(expected("restraint.reach", "> bar radius " + std::to_string(b.radius), r.reach));
  }
  impl_->restraints.push_back(r);
  return static_cast<int>(impl_->restraints.size()) - 1;
}

void Scene::add_fluid(int material, std::span<const Vec3> positions, const Vec3& velocity) {
  if (impl_->initialized) {
    impl_->add_fluid_running(material, positions, velocity);
    return;
  }
  if (material < 0 || material >= static_cast<int>(impl_->materials.size()))
    throw ConfigError(expected("fill: material id", "an existing material", material));
  if (!velocity.allFinite()) throw ConfigError("fill: velocity: expected finite numbers");
  for (std::size_t k = 0; k < positions.size(); ++k)
    if (!positions[k].allFinite()) throw ConfigError("fill: particle " + std::to_string(k) + " has a non-finite position");
  Particles& p = impl_->p;
  const std::size_t first = p.append(positions.size());
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const std::size_t i = first + k;
    p.position[i] = positions[k];
    if (impl_->def.dim == 2) p.position[i].z() = 0;
    p.velocity[i] = velocity;
    p.velocity_old[i] = velocity;  // no acceleration before the particle was made
    p.kind[i] = ParticleKind::fluid;
    p.material[i] = material;
    p.density[i] = impl_->materials[material].density;
  }
}

// Fluid added to a scene that has started (between runs, or by an inlet): the checks of a fill
// (finite, inside the formwork, no particle closer than 0.5 l0, the new ones included), then the
// particles are appended with the law's viscosity at rest; the neighbour lists are rebuilt.
void Scene::Impl::add_fluid_running(int material, std::span<const Vec3> positions, const Vec3& velocity) {
  // A script continued from a checkpoint passes again through the additions made before the run
  // the checkpoint was written in: they are in the restored state already.
  if (replaying()) return;
  check_not_running("add fluid");
  if (material < 0 || material >= static_cast<int>(materials.size()))
    throw ConfigError(expected("add fluid: material id", "an existing material", material));
  if (!velocity.allFinite()) throw ConfigError("add fluid: velocity: expected finite numbers");
  if (positions.empty()) return;
  std::vector<Vec3> x(positions.begin(), positions.end());
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!x[k].allFinite()) throw ConfigError("add fluid: particle " + std::to_string(k) + " has a non-finite position");
    if (def.dim == 2) x[k].z() = 0;
    domain.wrap(x[k]);
    bool below = false;
    if (const int a = outside_bounds(x[k], 0.0, below); a >= 0)
      throw ConfigError("add fluid: particle at " + format_vec(x[k]) + " lies outside the formwork (" + "xyz"[a] +
                        " beyond the boundary particles)");
  }
  // Overlap: the new particles against every active particle and against each other.
  const std::size_t n0 = p.size();
  std::vector<Vec3> all(p.position.begin(), p.position.end());
  all.insert(all.end(), x.begin(), x.end());
  std::vector<std::uint8_t> query(all.size(), 0), target(all.size(), 1);
  for (std::size_t i = 0; i < n0; ++i) target[i] = p.active[i];
  for (std::size_t k = 0; k < x.size(); ++k) query[n0 + k] = 1;
  mps::NeighbourList close;
  close.build(all, query, target, 0.5 * def.spacing - 1e-9, domain);
  for (std::size_t k = 0; k < x.size(); ++k)
    if (!close.of(n0 + k).empty()) {
      const auto j = close.of(n0 + k)[0];
      throw ConfigError("add fluid: particle at " + format_vec(x[k]) + " overlaps " +
                        (j >= static_cast<std::int32_t>(n0) ? std::string("another new particle")
                         : p.kind[j] == ParticleKind::fluid ? std::string("fluid particle")
                                                            : "wall '" + walls[p.wall[j]].def.name + "' particle") +
                        " at " + format_vec(all[j]) + " (closer than 0.5 l0)");
    }
  append_fluid(material, x, velocity);
}

std::size_t Scene::Impl::append_fluid(int material, std::span<const Vec3> x, const Vec3& velocity) {
  const std::size_t first = p.append(x.size());
  const auto rest = rheology::evaluate(materials[material].law, rheology::PointState{});
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::size_t i = first + k;
    p.position[i] = x[k];
    p.velocity[i] = velocity;
    if (def.dim == 2) p.velocity[i].z() = 0;
    p.velocity_old[i] = p.velocity[i];  // no acceleration before the particle was made
    p.kind[i] = ParticleKind::fluid;
    p.material[i] = material;
    p.density[i] = materials[material].density;
    p.viscosity[i] = rest.viscosity;
    p.preyield_viscosity[i] = rest.preyield_viscosity;
    p.branch[i] = static_cast<std::int8_t>(rest.branch);
    p.active[i] = 1;
  }
  fluid_count += static_cast<long>(x.size());
  lists_valid = false;
  return first;
}

void Scene::Impl::compute_bounds() {
  has_bounds = false;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] != ParticleKind::fluid) {
      if (!has_bounds) bounds = Aabb{p.position[i], p.position[i]};
      bounds.lo = bounds.lo.cwiseMin(p.position[i]);
      bounds.hi = bounds.hi.cwiseMax(p.position[i]);
      has_bounds = true;
    }
}

void Scene::initialize() {
  Impl& s = *impl_;
  if (s.initialized) return;
  const SceneDef& d = s.def;
  Particles& p = s.p;
  const double l0 = d.spacing;
  s.fluid_count = 0;
  for (auto k : p.kind) s.fluid_count += k == ParticleKind::fluid;
  if (s.fluid_count == 0 && s.inlet_defs.empty())
    throw ConfigError("scene: no fluid particles (fill a region with a material, or add an inlet, before running)");
  if (d.threads > 0) omp_set_num_threads(d.threads);
  s.lc = mps::ideal_lattice(d.dim, l0, d.re_density * l0, d.re_laplacian * l0);

  // Periodic axes: wrap positions into the period.
  for (auto& x : p.position) s.domain.wrap(x);

  // Boundary density for the PPE: the mean density of the fluid.
  double rho_sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) rho_sum += p.density[i];
  if (s.fluid_count > 0) {
    s.wall_density = rho_sum / double(s.fluid_count);
  } else {  // an empty form filled by inlets: the mean density of what they pour
    rho_sum = 0;
    for (const auto& in : s.inlet_defs) rho_sum += s.materials[in.material].density;
    s.wall_density = rho_sum / double(s.inlet_defs.size());
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] != ParticleKind::fluid) p.density[i] = s.wall_density;

  for (const auto& m : s.materials) {
    s.need_rheology |= rheology::needs_shear_rate(m.law);
    s.need_normal_stress |= rheology::needs_normal_stress(m.law);
    s.need_strain |= rheology::accumulates_strain(m.law);
  }
  // Plugs (yield_projection): Bingham materials with a yield stress. Not VGM, mortar or the CA
  // assembly: their pre-yield lines are the paper's finite slopes (VGM: tau_f / gamma_dot_f, a
  // physical viscoelastic stage), and their yield stress follows sigma_n (docs/rheology.md).
  s.plug_material.assign(s.materials.size(), 0);
  s.any_plugs = false;
  for (std::size_t k = 0; k < s.materials.size(); ++k)
    if (const auto* b = std::get_if<rheology::Bingham>(&s.materials[k].law); b && d.yield_projection && b->yield_stress > 0) {
      s.plug_material[k] = 1;
      s.any_plugs = true;
    }
  s.alg2_material.assign(s.materials.size(), 0);
  s.any_alg2 = false;
  for (std::size_t k = 0; k < s.materials.size(); ++k)
    if (const auto* b = std::get_if<rheology::Bingham>(&s.materials[k].law); b && d.yield_solver == "alg2" && b->yield_stress > 0) {
      s.alg2_material[k] = 1;
      s.any_alg2 = true;
      s.plug_material[k] = 0;
    }
  for (const auto& w : s.walls) {
    s.any_murata |= w.def.slip == WallSlip::murata;
    s.any_motion |= bool(w.motion);
  }
  s.init_bars();
  if (d.yield_solver == "alg2") {
    // The prototype's reach (docs/rheology.md, "ALG2"): one fluid, Bingham with a yield stress,
    // no rigid clusters, bars or Murata walls (their terms are in the assembled viscous step only).
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == ParticleKind::fluid && !s.alg2_material[p.material[i]])
        throw ConfigError("scene: yield_solver = \"alg2\" takes Bingham materials with yield_stress > 0 only; material '" +
                          s.materials[p.material[i]].name + "' is not one");
    if (!s.bodies.empty()) throw ConfigError("scene: yield_solver = \"alg2\" does not take rigid clusters (CA particles) yet");
    if (s.any_murata) throw ConfigError("scene: yield_solver = \"alg2\" does not take Murata slip walls yet");
    if (!s.bar_kernels.empty()) throw ConfigError("scene: yield_solver = \"alg2\" does not take bar walls yet");
    s.any_plugs = false;
    for (auto m : s.plug_material) s.any_plugs |= m != 0;
  }
  // Initial viscosity: the law at rest (a Newtonian scene never updates it again).
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) {
      const auto r = rheology::evaluate(s.materials[p.material[i]].law, rheology::PointState{});
      p.viscosity[i] = r.viscosity;
      p.preyield_viscosity[i] = r.preyield_viscosity;
      p.branch[i] = static_cast<std::int8_t>(r.branch);
    }

  // Bounds of the boundary particles at the start: fluid found outside them (less on the up axis,
  // where tops may be open) has left the formwork.
  s.compute_bounds();

  s.p.active.assign(p.size(), 1);
  s.update_walls(0.0, 0.0);

  // Fluid placed outside the formwork (beyond the boundary particles, less the open up side).
  for (std::size_t i = 0; i < p.size(); ++i) {
    bool below = false;
    if (p.kind[i] != ParticleKind::fluid) continue;
    if (const int k = s.outside_bounds(p.position[i], 0.0, below); k >= 0)
      throw ConfigError("fill: fluid particle at " + format_vec(p.position[i]) + " lies outside the formwork (" + "xyz"[k] +
                        " beyond the boundary particles, which span " + format_number(s.bounds.lo[k]) + " .. " +
                        format_number(s.bounds.hi[k]) + " m)");
  }

  // Overlap check: a fluid particle closer than 0.5 l0 to any other particle is a set-up error
  // (two fills of the same region, a fill through a wall).
  std::vector<std::uint8_t> query(p.size()), target(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    query[i] = p.kind[i] == ParticleKind::fluid;
    target[i] = s.p.active[i];
  }
  mps::NeighbourList close;
  close.build(p.position, query, target, 0.5 * l0 - 1e-9, s.domain);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (query[i] && !close.of(i).empty()) {
      const auto j = close.of(i)[0];
      throw ConfigError("fill: fluid particle at " + format_vec(p.position[i]) + " overlaps " +
                        (p.kind[j] == ParticleKind::fluid ? std::string("fluid particle")
                                                          : "wall '" + s.walls[p.wall[j]].def.name + "' particle") +
                        " at " + format_vec(p.position[j]) + " (closer than 0.5 l0); " +
                        std::to_string(close.pairs()) + " overlapping pairs in all");
    }
  s.init_bodies();
  s.initialized = true;
}

double Scene::time() const { return impl_->clock.time; }
long Scene::steps() const { return impl_->clock.steps; }
const Particles& Scene::particles() const { return impl_->p; }
double Scene::n0_density() const { return impl_->lc.n0_density; }
double Scene::n0_laplacian() const { return impl_->lc.n0_laplacian; }
double Scene::lambda() const { return impl_->lc.lambda; }

}  // namespace scc
