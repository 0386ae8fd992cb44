// Stage: plugs, the rigid-region projection of unyielded yield-stress fluid (scene parameter
// `yield_projection`; docs/rheology.md, "Does an unyielded region stay at rest?", issue 10).
//   mark_unyielded (after the implicit viscous step): reads position, u_star, material, body;
//     writes predictor_shear_rate (state: the next step's law of these materials reads it,
//     plug_rate = "predictor") and plug (derived): -2 for a candidate (the PPE then takes its
//     velocity without pressure as u^n + dt (g + f), stages/pressure.cpp), -1 otherwise.
//   project_plugs (after the correction and its guards, before the rigid bodies): reads position,
//     plug, density and the walls; writes plug (the plug id), velocity and position (state).
//
// Why: the regularised Bingham law cannot hold a region at rest on a disordered arrangement. The
// pressure correction, which comes after the viscous step, puts velocity noise on it (the
// gradient error of the hydrostatic pressure) that no viscosity resists, and the noise's shear
// rates (1e-2 1/s) put the particles on the yielded branch. The test therefore reads the viscous
// predictor u*, which the pre-yield viscosity has smoothed, and the projection acts after the
// correction, on the velocity that moves the particles.
//
// The method:
//   1. Unyielded: fluid of a material with a yield stress (Bingham, tau_y > 0; plug_material),
//      not in a rigid body, whose law is on its pre-yield branch at gamma_dot(u*) (the rheology
//      stage's corrected gradient applied to u*): gamma_dot(u*) < gamma_dot_c = tau_y/(eta_0 - eta_p),
//      i.e. the stress of the pre-yield line below the yield stress. Pockets: a particle with at
//      least pocket_share (3/4) of its links unyielded (fixed no-slip wall particles count as
//      unyielded) joins, pocket_passes (3) times.
//   2. Plugs: the connected sets of unyielded particles, linked by pairs closer than plug_link
//      (1.5 l0, the first shell of a lattice and its diagonals, at the positions after the
//      correction; minimum image on periodic axes).
//   3. A plug with a fluid member closer than plug_wall (1.2 l0) to a particle of a fixed no-slip
//      wall is at rest: u = 0 (the wall's velocity). A plug touching a moving wall is left as it
//      is (no rigid motion is imposed on it). Any other plug takes its rigid motion, the
//      mass-weighted least-squares projection V + omega x d of rigid_projection
//      (scc/sim/rigid_body.hpp, the same projection as the PMS update of the rigid clusters): it
//      keeps the plug's linear and angular momentum. A plug that wraps round a periodic axis (its
//      positions unwrapped along the links disagree by more than l0 with some link) takes V alone:
//      a rotation does not fit the period.
//   4. The position follows the velocity as in the correction: x += dt (u_new - u).
// A rigid motion has no divergence, so the projection keeps the incompressibility the PPE gave
// (to first order in dt for the rotation).
#include <cmath>
#include <vector>

#include "scc/core/error.hpp"
#include "scc/rheology/law.hpp"
#include "scc/sim/rigid_body.hpp"
#include "sim/scene_impl.hpp"
#include "stages/assembly.hpp"

namespace scc {

namespace {
constexpr double plug_link = 1.5;  // l0: two unyielded particles closer than this are one plug
constexpr double plug_wall = 1.2;  // l0: a plug member this close to a fixed no-slip wall particle sticks
constexpr double pocket_share = 0.75;  // of a particle's links unyielded: it is in a pocket
constexpr int pocket_passes = 3;
constexpr std::int32_t candidate = -2;  // Scene::Impl::plug_unyielded
}  // namespace

void Scene::Impl::mark_unyielded() {
  const long n = static_cast<long>(p.size());
  // Dynamic: the fluid comes in one run of indices (walls first); halves by index left one
  // thread idle (docs/benchmarks.md, sessions 13 and 24).
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < n; ++i) {
    p.plug[i] = -1;
    if (p.kind[i] != ParticleKind::fluid || p.body[i] >= 0 || !plug_material[p.material[i]]) continue;
    rheology::PointState st;
    st.shear_rate = shear_rate_of(i, p.u_star);
    p.predictor_shear_rate[i] = st.shear_rate;
    st.shear_strain = p.shear_strain[i];
    if (rheology::evaluate(materials[p.material[i]].law, st).branch == rheology::Branch::preyield) p.plug[i] = candidate;
  }
  // Pockets: yielded fluid enclosed by unyielded fluid cannot flow; left out of the plugs, it is
  // squeezed by the PPE between plugs that do not move and rattles (2-3 cm/s at the bed of the
  // inclined-plane deposit). A plug material's particle with at least pocket_share of its links
  // (fluid and no-slip wall particles within plug_link; a fixed wall counts as unyielded) unyielded
  // becomes unyielded; pocket_passes passes fill pockets a few particles wide from their rims. A
  // particle at the edge of a plug over a sheared layer, or in the first row of a sheared layer on
  // the bed, has about half its links unyielded and stays yielded.
  const double link2 = plug_link * plug_link * def.spacing * def.spacing;
  std::vector<std::uint8_t> fill(p.size());
  for (int pass = 0; pass < pocket_passes; ++pass) {
#pragma omp parallel for schedule(dynamic, 256)
    for (long i = 0; i < n; ++i) {
      fill[i] = 0;
      if (p.plug[i] == candidate || p.kind[i] != ParticleKind::fluid || p.body[i] >= 0 || !plug_material[p.material[i]])
        continue;
      int links = 0, unyielded = 0;
      for (auto j : nbr.near(i)) {
        if (p.kind[j] == ParticleKind::dummy || domain.delta(p.position[i], p.position[j]).squaredNorm() >= link2) continue;
        if (p.kind[j] == ParticleKind::wall) {  // a fixed no-slip wall is a plug at rest
          const WallState& w = walls[p.wall[j]];
          if (!p.active[j] || w.def.slip != WallSlip::no_slip) continue;
          ++links;
          unyielded += !w.motion;
          continue;
        }
        ++links;
        unyielded += p.plug[j] == candidate;
      }
      fill[i] = links > 0 && unyielded >= pocket_share * links;
    }
    for (long i = 0; i < n; ++i)
      if (fill[i]) p.plug[i] = candidate;
  }
}

void Scene::Impl::project_plugs(double dt) {
  const long n = static_cast<long>(p.size());
  const double l0 = def.spacing;
  const double link2 = plug_link * plug_link * l0 * l0;
  const double wall2 = plug_wall * plug_wall * l0 * l0;
  const double vol = std::pow(l0, def.dim);
  std::vector<std::int32_t> members;
  std::vector<Vec3> unwrapped(p.size());
  std::vector<double> mass;
  std::vector<Vec3> offset, vel;
  std::int32_t id = 0;
  for (long seed = 0; seed < n; ++seed) {
    if (p.plug[seed] != candidate) continue;
    // The plug of `seed`, breadth first; positions unwrapped along the links.
    members.assign(1, static_cast<std::int32_t>(seed));
    p.plug[seed] = id;
    unwrapped[seed] = p.position[seed];
    bool at_rest = false, moving_wall = false, wraps = false;
    for (std::size_t k = 0; k < members.size(); ++k) {
      const auto i = members[k];
      for (auto j : nbr.near(i)) {
        const Vec3 r = domain.delta(p.position[i], p.position[j]);
        const double d2 = r.squaredNorm();
        if (p.kind[j] == ParticleKind::wall) {
          const WallState& w = walls[p.wall[j]];
          if (d2 < wall2 && p.active[j] && w.def.slip == WallSlip::no_slip) (w.motion ? moving_wall : at_rest) = true;
          continue;
        }
        if (p.kind[j] != ParticleKind::fluid || d2 >= link2) continue;
        if (p.plug[j] == candidate) {
          p.plug[j] = id;
          unwrapped[j] = unwrapped[i] + r;
          members.push_back(j);
        } else if (p.plug[j] == id && (unwrapped[j] - unwrapped[i] - r).squaredNorm() > l0 * l0) {
          wraps = true;
        }
      }
    }
    ++id;
    if (moving_wall) continue;
    Vec3 target_v = Vec3::Zero(), omega = Vec3::Zero(), centre = Vec3::Zero();
    if (!at_rest) {
      mass.clear();
      offset.clear();
      vel.clear();
      double M = 0;
      for (auto i : members) {
        mass.push_back(p.density[i] * vol);
        M += mass.back();
        centre += mass.back() * unwrapped[i];
      }
      centre /= M;
      for (auto i : members) {
        offset.push_back(wraps ? Vec3::Zero() : Vec3(unwrapped[i] - centre));
        vel.push_back(p.velocity[i]);
      }
      const RigidMotion m = rigid_projection(mass, offset, vel, def.dim);
      target_v = m.velocity;
      omega = m.omega;
    }
    for (auto i : members) {
      Vec3 u = target_v + omega.cross(Vec3(unwrapped[i] - centre));
      if (at_rest || wraps) u = target_v;
      if (def.dim == 2) u.z() = 0;
      p.position[i] += dt * (u - p.velocity[i]);
      domain.wrap(p.position[i]);
      p.velocity[i] = u;
    }
  }
}

}  // namespace scc
