#pragma once
// Internal state of a Scene, shared by scene.cpp (set-up), step.cpp (the I-MPS step), run.cpp
// (run loop, output, progress) and probes.cpp.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "scc/core/error.hpp"
#include "scc/io/run_writer.hpp"
#include "scc/mps/bar.hpp"
#include "scc/mps/kernel.hpp"
#include "scc/mps/neighbours.hpp"
#include "scc/sim/rigid_body.hpp"
#include "scc/sim/scene.hpp"
#include "scc/solver/linear_solver.hpp"
#include "stages/assembly.hpp"

namespace scc {

struct WallState {
  WallDef def;
  WallMotion motion;                 // empty: fixed
  Vec3 displacement{0, 0, 0};        // current displacement from the initial position
  std::vector<std::int32_t> members; // particle indices
  std::vector<Vec3> initial;         // initial positions of the members
  Vec3 velocity{0, 0, 0};            // current velocity (uniform over the wall)
  bool removed = false;              // taken away between stages (Scene::remove_wall): no members
};

// The totals of an inlet or outlet, found by name: the definitions are the script's and may be
// added later in the script than the checkpoint was read (a restart replays the stages), so the
// states are kept apart and matched by name.
struct InletState {
  std::string name;
  InletTotals totals;
};
struct OutletState {
  std::string name;
  OutletTotals totals;
};

// The runs of the scene as stages of one sequence: the output file the last run wrote (a run with
// RunDef::append writes on in it) and every stage's name and times.
struct Sequence {
  std::string output;        // HDF5 file of the last run ("" = none)
  int frames = 0;            // frames in it
  double last_frame = -std::numeric_limits<double>::infinity();  // s, time of its last frame
  int first_stage = 0;       // index in `stages` of the run that started the file
  std::vector<io::StageRecord> stages;  // one per run begun (first_frame = -1 without output)
};

// Rigid clusters (RigidBody, the PMS update): scc/sim/rigid_body.hpp; the viscous step's pair
// rule for their members: scc/rheology/pair_viscosity.hpp.

// The clock and the time-step controller: part of the state a checkpoint holds.
struct Clock {
  double time = 0;     // s
  long steps = 0;      // accepted steps
  double dt_last = 0;  // s, of the last accepted step
  double dt_limit = std::numeric_limits<double>::infinity();  // s, lowered by a rejected step
};

// The schedule and the totals of the run in progress (Scene::run): part of the state, so a run
// continued from a checkpoint writes its frames, probes and checkpoints at the same times.
struct RunState {
  int begun = 0;           // scene:run calls begun on this scene (the one in progress counts)
  bool in_progress = false;
  double t_start = 0;      // s, simulated time when the run began
  long step0 = 0;          // accepted steps before the run began
  double next_frame = 0, last_frame = -std::numeric_limits<double>::infinity();  // s
  int frames = 0;          // frames in the run's file
  double next_probe = 0, last_probe = -std::numeric_limits<double>::infinity();  // s
  std::vector<std::vector<double>> probe_rows;  // t and the probe columns, one row per sample
  double next_checkpoint = std::numeric_limits<double>::infinity();  // s, simulated
  double wall_before = 0;  // s of wall time spent in the run before it was continued
  // stop = "still": the time the rest window in progress began (the fluid's positions then are
  // the particles' rest_anchor); NaN: none yet.
  double still_anchor = std::numeric_limits<double>::quiet_NaN();
  RunReport totals;        // counters of the run so far
  std::vector<std::pair<std::string, std::string>> parameters;  // the case's parameters (--set)
};

// The state of a simulation: everything the next step reads and a checkpoint holds. The scene's
// definition (materials, walls' geometry and motion laws, restraints) is rebuilt by the case
// script; the state is what the steps changed. Scene::Impl is a State plus the set-up and the
// scratch of the step, so the stages read it by the same names.
struct State {
  Particles p;                     // every field of the registry (sim/particles.hpp)
  std::vector<WallState> walls;    // members, pose (displacement) and velocity of each wall
  std::vector<RigidBody> bodies;   // members and pose of each rigid cluster
  Clock clock;                     // time, steps and the time-step controller
  long fluid_count = 0;            // fluid particles in the run
  long removed_count = 0;          // fluid particles taken out of the run (splashed out)
  double removed_volume = 0;       // m^3 (per metre in 2D)
  bool lists_valid = false;        // false: rebuild the lists before the next use (x_list holds
                                   // the positions of the last build)
  RunState run;                    // the run in progress
  std::vector<RunReport> finished; // reports of the runs that ended (a restart returns them)
  std::vector<InletState> inlets;  // totals per inlet (casting)
  std::vector<OutletState> outlets;
  Sequence sequence;               // stages and the sequence's output file
};

// What a rejected step restores: the registry's state fields, wall and body poses, the clock.
struct StepUndo {
  Particles p;
  struct WallPose { Vec3 displacement, velocity; };
  struct BodyPose { Vec3 centre; Eigen::Quaterniond orientation; Vec3 velocity, omega; };
  std::vector<WallPose> walls;
  std::vector<BodyPose> bodies;
  Clock clock;
};

struct Scene::Impl : State {
  SceneDef def;
  std::vector<MaterialDef> materials;
  std::vector<RebarRestraintDef> restraints;
  std::vector<InletDef> inlet_defs;    // by inlet id (sim/casting.cpp)
  std::vector<OutletDef> outlet_defs;  // by outlet id
  bool running = false;                // inside Scene::run: the scene may not be changed
  std::vector<char> inlet_warned;      // a blocked exit was reported (once per inlet)
  mps::Domain domain;
  mps::LatticeConstants lc;
  mps::NeighbourList nbr;
  bool lists_hidden = false;          // wall particles were hidden since the lists were made
  std::unique_ptr<solver::LinearSolver> pressure_solver, viscosity_solver;
  // Viscosity at the new velocity (docs/method.md): the velocity whose shear rate the rheology
  // stage reads (null: p.velocity), the extrapolated one's storage, the Picard passes' solver at
  // viscosity_pass_tolerance (null: viscosity_solver), whether the next viscous solve starts from
  // u* (a Picard pass) or from u^n, and the viscosities before a pass (viscosity_pass_change).
  const std::vector<Vec3>* rheology_velocity = nullptr;
  std::vector<Vec3> extrapolated_velocity;
  std::unique_ptr<solver::LinearSolver> viscosity_solver_pass;
  bool viscous_warm_start = false;
  bool viscous_pass_solver = false;
  std::vector<double> pass_viscosity;
  StepUndo undo;                      // the state before the step in progress
  bool progress_warnings = true;      // rejected steps reported on stderr
  bool progress_line_open = false;    // a progress line rewritten in place is on the terminal
  bool initialized = false;
  bool restored = false;              // the state was read from a checkpoint (RunDef::restart)
  int run_calls = 0;                  // Scene::run calls in this process
  int retries_override = -1;          // >= 0: replaces def.max_retries (RunDef::on_fault = "stop")
  double wall_density = 1000;         // density assigned to boundary particles in the PPE
  bool has_bounds = false;            // fluid must stay within the boundary particles' bounds
  Aabb bounds;                        // (no upper bound on the "up" axis: open tops)
  // What the scene's laws need (a scene runs only what it needs).
  bool need_rheology = false, need_normal_stress = false, need_strain = false, any_murata = false,
       any_motion = false;
  // yield_projection is on and some material has it (plug_material[m]: Bingham with tau_y > 0).
  bool any_plugs = false;
  static constexpr std::int32_t plug_unyielded = -2;  // `plug` of a candidate between the two plug stages
  std::vector<std::uint8_t> plug_material;

  // Round bars met through their geometry (stages/bars.cpp; docs/method.md, "Bars"): every bar
  // of a wall with bars, built at initialize from the walls' definitions. Empty in a scene
  // without bars, which then pays nothing for them.
  struct BarRef {
    int wall = -1;         // the bars' wall
    Vec3 a;                // first axis end at the wall's initial pose, m (the wall's displacement moves it)
    Vec3 e;                // unit axis direction, a -> b
    double length = 0;     // axis length |b - a|, m
    double radius = 0;     // m
    int kernel = -1;       // index in bar_kernels
    bool viscous = false;  // no-slip: the viscous bar term (free-slip and Murata bars: none)
  };
  std::vector<BarRef> bar_refs;
  std::vector<mps::BarKernel> bar_kernels;  // one per distinct radius (and dim)
  std::vector<std::int8_t> wall_bar_term;   // per wall: 1 if its bars replace its particles in
                                            // the number density, the PPE, the pressure gradient
                                            // and the viscous step, and its guard is the axis one
  // Boundary particle j of a wall met through its bars' geometry (its particles are then only
  // drawn and take part in the divergence and the collision guard).
  bool bar_particle(std::size_t j) const {
    return !wall_bar_term.empty() && p.kind[j] != ParticleKind::fluid && wall_bar_term[p.wall[j]];
  }
  // The bars' share of the number density and neighbour count of a fluid particle at x (scc/mps/bar.hpp).
  void add_bar_density(const Vec3& x, double& nd, double& count) const;
  // Where position x lies from bar `b`: t, along the axis from its first end (m), rho, the distance
  // to the axis line (m; minimum image), radial, the offset from the axis (length rho), and
  // inside: x projects onto the segment (always in 2D, where a bar is a disc).
  struct AxisPoint {
    double t = 0, rho = 0;
    Vec3 radial = Vec3::Zero();
    bool inside = false;
  };
  AxisPoint axis_point(const BarRef& b, const Vec3& x) const;
  // The share of the kernel's axial extent at q that overlaps the bar: 1 inside, 1/2 at an end's
  // plane, 0 beyond re; always 1 for a 2D disc.
  double axial_share(const BarRef& b, const AxisPoint& q) const;
  void init_bars();
  // Adds the bar terms of fluid particle i to the viscous row: diag += eta_i kappa along,
  // rhs += eta_i kappa along u_wall.
  void add_bar_terms(std::size_t i, double& diag, Vec3& rhs) const;
  int bar_guard();  // fluid kept R + 0.3 l0 off bar axes; returns how many were put back

  // Scratch of the step, kept to avoid reallocation.
  std::vector<std::int32_t> unknown;  // particle -> unknown index, -1 if none
  std::vector<std::int32_t> slip_wall;  // fluid particle -> nearest murata wall particle, -1 if none
  std::vector<Vec3> grad_old;           // pressure predictor: grad p^n at r^n (empty: plain scheme)
  std::vector<Vec3> guard_du;           // collision guard: velocity change per particle
  std::vector<Vec3> ppe_velocity;       // PPE: the velocity whose divergence is taken, per particle
  std::vector<double> predictor_pressure;  // max(p^n, 0), whose gradient the predictor takes
  std::vector<double> wall_viscosity;      // Pa s: the viscosity of a row's wall and bar terms (viscous step)
  // One set of system buffers serves the viscous step and the PPE in turn (they are never alive at
  // once): the larger of the two matrices, about 1.5 kB per fluid particle in 3D, held once.
  LinearSystem system;
  RowCaps caps;                         // room per row of either system (row_caps)
  std::vector<std::int32_t> escaped;    // fluid that went over the top of the formwork this step

  void check_not_initialized(const char* what) const;
  void check_not_running(const char* what) const;
  void add_fluid_running(int material, std::span<const Vec3> positions, const Vec3& velocity);
  // Appends fluid particles (already checked) with the law's viscosity at rest; returns the first.
  std::size_t append_fluid(int material, std::span<const Vec3> x, const Vec3& velocity);
  // Casting (sim/casting.cpp).
  InletState& inlet_state(int k);
  OutletState& outlet_state(int k);
  const InletState* find_inlet_state(int k) const;
  const OutletState* find_outlet_state(int k) const;
  // The exit's lattice points of inlet k with its exit centre at c.
  std::vector<Vec3> exit_points(int k, const Vec3& c) const;
  Vec3 inlet_centre(int k, double t) const;
  // At a run's start (only < 0) or for inlet `only`: exits inside, not into a wall, rates feasible.
  void check_inlets(double dt, int only = -1);
  void pour_inlets(double t, double dt, StepReport& rep);  // after an accepted step
  // The free points of a layer become particles (the place a two-phase inlet would split them).
  void emit_layer(int k, const std::vector<Vec3>& points, const Vec3& velocity);
  void drain_outlets(StepReport& rep);  // after an accepted step
  // Takes out the particles with mask[i] != 0 (walls and bodies keep their members).
  void erase_particles(const std::vector<std::uint8_t>& mask);
  void renumber_members(const std::vector<std::int32_t>& map);  // walls' and bodies' members
  // Between steps (reorder_threshold): particles renumbered in the neighbour grid's cell order,
  // and how far they are from it (stages/neighbours.cpp).
  void reorder_particles();
  double disorder() const;
  std::vector<std::uint8_t> order_groups() const;
  bool lists_stale(double dt) const;  // update_neighbours(dt) would rebuild
  void compute_bounds();  // has_bounds and bounds from the boundary particles
  // True while a script continued from a checkpoint has not yet reached the run the checkpoint
  // was written in (or after): a change it makes to the scene is in the restored state already.
  bool replaying() const { return restored && run_calls < run.begun; }
  // The nearest first-layer particle within 1.5 l0 of fluid particle i whose wall passes `accept`,
  // or -1 (the wall a particle touches, for the slip stress and the surface guard).
  template <class Accept>
  std::int32_t nearest_wall(std::size_t i, Accept&& accept) const {
    double best = 1.5 * def.spacing;
    std::int32_t found = -1;
    for (auto j : nbr.near(i)) {
      if (p.kind[j] != ParticleKind::wall || !accept(walls[p.wall[j]])) continue;
      const double d = domain.delta(p.position[i], p.position[j]).norm();
      if (d < best) { best = d; found = j; }
    }
    return found;
  }

  // Axis (0..2) on which x lies more than tol beyond the boundary particles' bounds (the up axis
  // only below), or -1; `below` tells the side.
  int outside_bounds(const Vec3& x, double tol, bool& below) const {
    if (!has_bounds) return -1;
    const int up = def.dim - 1;
    for (int k = 0; k < def.dim; ++k) {
      if (def.periodic[k]) continue;
      below = x[k] < bounds.lo[k] - tol;
      if (below || (k != up && x[k] > bounds.hi[k] + tol)) return k;
    }
    return -1;
  }
  // No-slip walls (Morris et al. 1997): boundary particle j, at depth d_j behind the wall surface,
  // carries for fluid particle i (at height h_i above it) the velocity u_w - (beta - 1)(u_i - u_w),
  // beta = 1 + d_j / max(h_i, l0/4), so the velocity vanishes on the wall surface, not on the
  // boundary particles. Returns beta.
  // For the particles of a bar wall with the bar term the depths come from the bar: h_i = rho_i - R,
  // d_j = R - rho_j (exact distances to the nearest bar's axis; stages/bars.cpp).
  double noslip_beta(std::size_t i, std::size_t j, const Vec3& rij) const {
    if (bar_particle(j)) return bar_beta(i, j);
    const double dj = (p.layer[j] - 0.5) * def.spacing;
    const double hi = -rij.dot(p.normal[j]) - dj;
    return 1.0 + dj / std::max(hi, 0.25 * def.spacing);
  }
  double bar_beta(std::size_t i, std::size_t j) const;
  // A boundary particle acts through its face only. A fluid particle and a boundary particle are
  // occluded unless the fluid lies in front of the boundary particle's face, (x_f - x_w) . n_w >
  // l0/4 (fluid touching a wall sits about l0 in front of its first layer, the guards keep it
  // 0.8 l0 off; a particle without a normal faces every way); two boundary particles are
  // occluded when one lies more than l0/2 behind the other's face (the particles of one face
  // stay coupled). rij =
  // x_j - x_i. What this cuts: the far face of a thin wall (the L-box gate: 3 layers, both faces
  // wall particles, 2 l0 apart), the floor under it and the gate's bottom edge beside the fluid.
  // Without it the PPE coupled the fluid to the pressure behind the wall, p = 0 on a dry face
  // (docs/method.md, step 8, "No pressure through walls").
  bool occluded(std::size_t i, std::size_t j, const Vec3& rij) const {
    const bool wi = p.kind[i] != ParticleKind::fluid, wj = p.kind[j] != ParticleKind::fluid;
    if (wi && wj) {
      const double h = 0.5 * def.spacing;
      return rij.dot(p.normal[j]) > h || -rij.dot(p.normal[i]) > h;
    }
    const double front = 0.25 * def.spacing;
    if (wj) return p.normal[j].squaredNorm() > 0 && -rij.dot(p.normal[j]) <= front;  // i not in front of j
    if (wi) return p.normal[i].squaredNorm() > 0 && rij.dot(p.normal[i]) <= front;   // j not in front of i
    return false;
  }
  // Checkpoints (sim/checkpoint.cpp): the State written to / read from an HDF5 file.
  void write_checkpoint(const std::string& path) const;
  void read_checkpoint(const std::string& path);
  void save_state(StepUndo& u) const;
  void restore_state(const StepUndo& u);
  StepReport advance(double dt);  // one attempt at a step of dt; throws on failure
  double step_error(double dt) const;  // m/s^2: the adaptive step's local error per unit step (step.cpp)
  void reject(const Error& e, double& dt, int& rejected);
  void update_walls(double t_new, double dt);
  // Rebuilds the lists if needed (dt: the step about to be taken, for the motion within it); true if it did.
  bool update_neighbours(double dt);
  double list_radius() const;  // m: re_max + skin, the lists' radius
  void build_lists(const std::vector<Vec3>& at);  // the lists of the active particles at `at`
  // One-pass CSR assembly (stages/assembly.cpp): room per row from the caps, then the runs of
  // rows moved together.
  const RowCaps& row_caps();
  void begin_rows(LinearSystem& sys, const std::vector<std::int32_t>& cap, int rhs) const;
  void end_rows(LinearSystem& sys) const;
  double choose_dt();
  void compute_rheology(double dt);
  // gamma_dot = sqrt(2 D:D) of the velocity field `vel` at fluid particle i (the rheology stage's
  // corrected gradient; no-slip walls mirrored with their own velocity); if sw is given, also the
  // MPS weights and weighted clamped pressures of the fluid neighbours (the normal stress).
  double shear_rate_of(std::size_t i, const std::vector<Vec3>& vel, double* sw = nullptr, double* swp = nullptr) const;
  // The corrected velocity gradient G = grad u of `vel` at fluid particle i that shear_rate_of
  // reads (the plain MPS gradient where the neighbourhood is degenerate), with the M^-1 it used
  // (the identity there) in minv; walls_move = false: no-slip walls taken at rest; sw, swp as above.
  Mat3 velocity_gradient_of(std::size_t i, const std::vector<Vec3>& vel, bool walls_move, Mat3* minv = nullptr,
                            double* sw = nullptr, double* swp = nullptr) const;
  // Plugs (stages/plugs.cpp; yield_projection): after the viscous step, marks in `plug` (-2) the
  // fluid whose law is on its pre-yield branch at the shear rate of u*; after the guards, moves
  // each connected set of them rigidly (at rest where it touches a fixed no-slip wall).
  void mark_unyielded();
  void project_plugs(double dt);
  double restraint_stress(std::size_t i, double dt);  // Eq. 17 term; advances restraint_strain
  double diagonal_share(const solver::SparseMatrix& A) const;  // stages/viscosity.cpp
  int solve_viscosity(double dt, StepReport& rep);
  void compute_predictor();  // grad_old: the pressure predictor's grad p^n (stages/viscosity.cpp)
  // ALG2 (stages/yield_alg2.cpp): which materials it serves, and per particle the multiplier
  // (Pa), the relaxed strain rate gamma (1/s), M^-1 of the corrected gradient and a work tensor.
  std::vector<std::uint8_t> alg2_material;
  bool any_alg2 = false;
  std::vector<Mat3> alg2_lambda, alg2_gamma, alg2_minv, alg2_work;
  void yield_alg2(double dt, StepReport& rep);
  // The rheology stage and the viscous solve, with the scene's viscosity_rate and Picard passes
  // (sim/step.cpp); the iterations of all solves go into rep.
  void rheology_and_viscosity(double dt, StepReport& rep);
  int collision_guard(double dt, std::vector<Vec3>& pos, std::vector<Vec3>& vel);
  // Share of their per-step correction that the collision guard and the PPE density term apply in a
  // step of dt: min(1, dt / guard_time), so that with guard_time > 0 they act per unit time (their
  // effect over a second does not grow as the step shrinks); 1 with guard_time = 0.
  double guard_fraction(double dt) const {
    return def.guard_time > 0 ? std::min(1.0, dt / def.guard_time) : 1.0;
  }
  int surface_guard();  // fluid kept 0.3 l0 off wall surfaces; returns how many were put back
  double wall_push(std::size_t i, std::int32_t& jw) const;  // surface_guard's push for one particle
  int body_wall_guard(RigidBody& b);  // the surface guard for a body after its pose update
  // Sets number_density and surface; returns the fluid particles of closed cavities that
  // surface_open_count took off the free surface (0 with the option off).
  int free_surface();
  int open_cavities();  // surface_open_count (stages/pressure.cpp)
  std::vector<float> surface_neighbours;  // free_surface: each particle's neighbour count within re_density
  std::vector<char> cavity_seen;          // open_cavities: the particle's set has been walked
  std::vector<std::int32_t> cavity_set;   // open_cavities: the members of the set being walked
  void solve_pressure(double dt, StepReport& rep);
  // The coarse cells of the two-level preconditioner (scene options coarse_cell, in l0, and
  // coarse_max; stages/assembly.cpp): for each row, its particle's cubic cell, numbered 0, 1, ... in the order the
  // rows first reach them; empty (one level) when coarse_cell is 0 or there are fewer than
  // coarse_rows rows.
  std::vector<int> coarse_cells(const std::vector<std::int32_t>& rows) const;
  void correct(double dt);
  // p_hat = min of the neighbourhood pressure (repulsive) or p_i (plain MPS gradient)
  Vec3 pressure_gradient(std::size_t i, const std::vector<Vec3>& pos, const std::vector<double>& pr,
                         bool repulsive = true) const;
  void check_state();  // throws NumericalError; marks particles that splashed out in `escaped`
  bool over_wall_top(std::size_t i) const;
  void remove_escaped(StepReport& rep);
  void init_bodies();            // centres, offsets and inertia from the initial positions
  void init_body(RigidBody& b);
  void move_bodies(double dt);   // PMS: rigid motion from the members' momentum
};

}  // namespace scc
