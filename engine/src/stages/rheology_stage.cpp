// Stage: rheology. Reads position, velocity, pressure (last step's, as normal stress),
// shear_strain and restraint_strain; writes shear_rate, normal_stress, viscosity,
// preyield_viscosity and branch (derived) and advances restraint_strain (state; Eq. 17). The laws
// themselves live in engine/src/rheology/, one file per published method.
#include <algorithm>
#include <cmath>

#include "scc/core/error.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/operators.hpp"
#include "sim/scene_impl.hpp"
#include "stages/assembly.hpp"

namespace scc {

using mps::weight;
using stages::is_boundary;

Mat3 Scene::Impl::velocity_gradient_of(std::size_t i, const std::vector<Vec3>& vel, bool walls_move, Mat3* minv,
                                       double* sw, double* swp) const {
  const double re = def.re_density * def.spacing;
  Mat3 S = Mat3::Zero();
  mps::MomentMatrix m;
  for (auto j : nbr.near(i)) {
    if (is_boundary(p.kind[j]) && walls[p.wall[j]].def.slip != WallSlip::no_slip) continue;
    const Vec3 r = domain.delta(p.position[i], p.position[j]);
    if (is_boundary(p.kind[j]) && occluded(i, j, r)) continue;  // the far face of a thin wall
    const double d2 = r.squaredNorm();
    const double w = weight(std::sqrt(d2), re);
    if (w == 0) continue;
    // A wall particle carries its own velocity (vel is a fluid field: u* has none for walls).
    const Vec3 du = p.kind[j] == ParticleKind::fluid
                        ? Vec3(vel[j] - vel[i])
                        : Vec3(noslip_beta(i, j, r) * ((walls_move ? p.velocity[j] : Vec3::Zero()) - vel[i]));
    S += (w / d2) * du * r.transpose();
    m.add(r, w / d2);
    if (sw && p.kind[j] == ParticleKind::fluid) {
      *sw += w;
      *swp += w * std::max(p.pressure[j], 0.0);
    }
  }
  // Corrective matrix where the neighbourhood is not degenerate; plain MPS gradient otherwise
  // (the arithmetic of mps::corrected_velocity_gradient).
  const Mat3 M = m.normalised(lc.n0_density, def.dim);
  const bool corrected = std::abs(M.determinant()) > mps::well_spread_strain;
  const Mat3 Mi = corrected ? Mat3(M.inverse()) : Mat3::Identity();
  if (minv) *minv = Mi;
  const Mat3 Sn = (def.dim / lc.n0_density) * S;
  return corrected ? Mat3(Sn * Mi) : Sn;
}

double Scene::Impl::shear_rate_of(std::size_t i, const std::vector<Vec3>& vel, double* sw, double* swp) const {
  const Mat3 G = velocity_gradient_of(i, vel, true, nullptr, sw, swp);
  const Mat3 D = 0.5 * (G + G.transpose());
  return std::sqrt(2.0 * D.cwiseProduct(D).sum());
}

// Strain rate from the velocity gradient (corrective-matrix MPS gradient), normal stress from the
// clamped, neighbour-averaged pressure, and the effective viscosity of each particle's law.
void Scene::Impl::compute_rheology(double dt) {
  const long n = static_cast<long>(p.size());
  const bool lagged_rate = any_plugs && def.plug_rate == "predictor";
  // Dynamic: a scene's fluid comes in one run of indices (walls first), and halves by index
  // left one thread idle (docs/benchmarks.md, session 13).
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    double sw = 0, swp = 0;
    // The velocity of the shear rate: u^n, or (Picard pass, viscosity_rate = extrapolated) the
    // one rheology_velocity names (sim/step.cpp).
    const double gd = shear_rate_of(i, rheology_velocity ? *rheology_velocity : p.velocity, &sw, &swp);
    p.shear_rate[i] = gd;
    rheology::PointState st;
    st.shear_rate = gd;
    // yield_projection: a plug material's law reads the shear rate of the last viscous predictor,
    // not that of u^n, which carries the correction's noise (stages/plugs.cpp).
    if (lagged_rate && plug_material[p.material[i]] && p.body[i] < 0) st.shear_rate = p.predictor_shear_rate[i];
    st.shear_strain = p.shear_strain[i];
    if (need_normal_stress) {
      st.normal_stress = (std::max(p.pressure[i], 0.0) + swp) / (1.0 + sw);
      if (!restraints.empty()) st.normal_stress = std::max(0.0, st.normal_stress + restraint_stress(i, dt));
      p.normal_stress[i] = st.normal_stress;
    }
    const auto r = rheology::evaluate(materials[p.material[i]].law, st);
    p.viscosity[i] = r.viscosity;
    p.preyield_viscosity[i] = r.preyield_viscosity;
    p.branch[i] = static_cast<std::int8_t>(r.branch);
  }
}

namespace {
double distance_to_segment(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (x - (a + t * ab)).norm();
}
}  // namespace

// The shear strain counts from the moment the particle enters the interval of a bar set and is
// reset when it leaves; the stress acts only inside. With several sets the first that holds the
// particle applies. The restraint of bars whose wall has been taken away (remove_wall) no longer
// acts: the bars are gone.
double Scene::Impl::restraint_stress(std::size_t i, double dt) {
  const Vec3& x = p.position[i];
  for (const auto& r : restraints) {
    if (r.wall >= 0 && walls[r.wall].removed) continue;
    for (const auto& bar : r.bars)
      if (distance_to_segment(x, bar.a, bar.b) < r.reach) {
        p.restraint_strain[i] += p.shear_rate[i] * dt;
        return rheology::restraint_stress(r.law, p.restraint_strain[i]);
      }
  }
  p.restraint_strain[i] = 0;
  return 0;
}

}  // namespace scc
