#pragma once
// The scene: particles, materials, walls, and the I-MPS time step (see docs/method.md).
// Definition structs carry SI units, defaults and ranges; they are checked once when the object
// is made (ConfigError names the field, the value and the range).
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "scc/core/parameters.hpp"
#include "scc/core/types.hpp"
#include "scc/rheology/law.hpp"
#include "scc/rheology/rebar_restraint.hpp"
#include "scc/sim/casting.hpp"
#include "scc/sim/particles.hpp"

namespace scc {

// The scene parameters, each declared once: X(type, name, default, unit, allowed, doc). The name
// is the key of scc.scene{...}; allowed values are checked when the Scene is made (check_parameters,
// scc/core/parameters.hpp); docs/scripting.md's table is generated from this list. A new parameter
// is one line here (and the code that uses it). Not in the list: the periodic axes below, and the
// keys that only the Lua bindings read (origin, periodic; bindings/wrap_scene.cpp).
#define SCC_SCENE_PARAMETERS(X)                                                                                   \
  X(int, dim, 3, "-", closed(2, 3), "2 or 3; in 2D particles live in the x-y plane and \"up\" is +y")             \
  X(double, spacing, 0.01, "m", positive(), "l0, the initial particle spacing")                                   \
  X(Vec3, gravity, Vec3(0, 0, -9.81), "m/s^2", finite(), "gravity (scc.scene's default in 2D: {0, -9.81})")        \
  X(double, re_density, 2.1, "l0", closed(1.5, 4.0), "radius of the number density and the gradient")             \
  X(double, re_laplacian, 3.1, "l0", closed(1.5, 4.5), "radius of the Laplacian (viscosity, PPE)")                \
  X(double, surface_beta, 0.97, "-", open(0, 1), "free surface if n* < beta n0 ...")                               \
  X(double, surface_count, 0.85, "-", open_closed(0, 1), "... and the neighbour count < this share of N0")        \
  X(double, surface_hysteresis, 0.1, "-", closed(0, 0.5),                                                          \
    "h: a fluid particle on the free surface last step stays on it while n* < min(beta + h, 1) n0 and its neighbour count < (surface_count + h) N0 (no flag that chatters from step to step); 0: none") \
  X(double, surface_open_count, 0.0, "-", closed(0, 1),                                                         \
    "s: a connected set of free-surface fluid particles keeps its flags only if one of them has fewer than s N0 neighbours (the open surface; about 0.7 N0 on a flat one); a set without one is a closed cavity in the fluid and its particles take part in the PPE; 0: every flag kept") \
  X(double, courant, 0.2, "-", open_closed(0, 1), "dt <= courant l0 / |u|max and <= c sqrt(l0 / |g + f|), c = courant_acceleration or else courant") \
  X(double, courant_acceleration, 0.0, "-", closed(0, 1),                                                        \
    "the number of the acceleration bound dt <= c sqrt(l0 / |g + f|) (stability of the pressure predictor); 0: courant") \
  X(double, dt_max, 1e-3, "s", positive(), "largest time step")                                                    \
  X(double, dt_min, 1e-7, "s", positive(), "a step below this stops the run (NumericalError); <= dt_max")          \
  X(double, neighbour_skin, 0.2, "l0", closed(0, 2),                                                               \
    "neighbour lists hold pairs within re + skin and are rebuilt once a particle moved skin/2")                    \
  X(double, reorder_threshold, 0.0, "-", closed(0, 1),                                                             \
    "at a step that rebuilds the neighbour lists, the particles are renumbered in the grid's cell order when more than this share of them are out of it (0: never); follow a particle by its id") \
  X(int, max_retries, 4, "-", closed(0, 20),                                                                       \
    "a failed step (solver, runaway or leaked particle) is restored and retried with half the dt this many times") \
  X(double, dt_growth, 1.25, "-", closed(1, 10), "after a rejected step dt grows back by at most this factor per step") \
  X(double, dt_error_min, 0.0, "s", at_least(0), "adaptive step: the controller never asks for a step below this (the step of the fast flow; a step-independent jump, an impulsively moved wall, does not shrink it further)") \
  X(double, dt_error_cell, 4.0, "l0", positive(), "adaptive step: the edge of the cubic cells over which the change of acceleration is averaged") \
  X(double, dt_error_tolerance, 0.0, "m/s^2", at_least(0),                                                        \
    "adaptive step: the local error of the first-order step per unit step, e/dt = dt |a(n+1/2) - a(n-1/2)| / (dt + dt_prev) (a averaged over cells of dt_error_cell, rms over the fluid; docs/method.md, \"Adaptive step\"), is kept near this: the next dt = dt min(dt_growth, max(0.2, 0.9 tol / (e/dt))), not below dt_error_min; 0: off (and no estimate)") \
  X(double, collision_distance, 0.8, "l0", closed_open(0, 1), "collision guard: approaching pairs closer than this are pushed apart") \
  X(double, collision_restitution, 0.2, "-", closed(0, 1), "restitution of the collision guard")                  \
  X(double, density_weight, 0.01, "-", closed(0, 1), "gamma: share of the density-deviation source in the PPE")   \
  X(double, guard_time, 1e-3, "s", at_least(0),                                                                   \
    "the collision guard and the PPE density term apply min(1, dt / guard_time) of their per-step correction; 0: all of it every step") \
  X(double, compressibility, 0.0, "1/Pa", at_least(0), "alpha: weak compressibility of the PPE")                  \
  X(bool, incremental_pressure, true, "-", any(),                                                                  \
    "pressure predictor: u* carries -grad p^n, the PPE sees u* + (dt/rho) grad p^n (docs/method.md); false: plain projection") \
  X(double, predictor_limit, 2.0, "-", positive(),                                                    \
    "pressure predictor: |grad p^n| is limited to this times rho_i |g + f| (docs/method.md)")                    \
  X(std::string, pressure_solver, "cg", "-", one_of("cg|amg|eigen_cg|cholmod"),                                   \
    "linear solver of the PPE (amg: CG with hypre BoomerAMG; eigen_cg: Eigen's CG, the reference)")                \
  X(std::string, viscosity_solver, "cg", "-", one_of("cg|amg|eigen_cg|cholmod"), "linear solver of the implicit viscous step") \
  X(std::string, preconditioner, "jacobi", "-", one_of("jacobi|ichol"), "preconditioner of cg")                   \
  X(double, solver_tolerance, 1e-6, "-", open_closed(0, 1e-2), "relative residual of the linear solves (docs/benchmarks.md: 1e-6 gives the validations of 1e-8)") \
  X(double, pressure_tolerance, 0.0, "-", closed(0, 1e-2), "relative residual of the PPE; 0: solver_tolerance")   \
  X(double, viscosity_tolerance, 0.0, "-", closed(0, 1e-2), "relative residual of the viscous step; 0: solver_tolerance") \
  X(double, coarse_cell, 4.0, "l0", at_least(0),                                                                  \
    "cg with jacobi: a coarse correction over cubic cells of this edge (two-level preconditioner, docs/method.md); 0: none") \
  X(int, coarse_rows, 20000, "-", at_least(0),                                                                     \
    "the two-level preconditioner serves systems of at least this many rows (below, its set-up costs more than it saves)") \
  X(int, coarse_max, 4000, "-", at_least(1),                                                                       \
    "the two-level preconditioner's cells grow beyond coarse_cell so that there are about this many at most (the coarse Cholesky's cost)") \
  X(double, coarse_dominance, 0.5, "-", closed(0, 1),                                                             \
    "the viscous step skips the two-level preconditioner when every row's off-diagonal sum is below this share of its diagonal (Jacobi-CG then needs a few iterations: water); 0: never skips") \
  X(bool, coarse_bodies, true, "-", any(),                                                                          \
    "two-level preconditioner: all rows of a rigid cluster in the coarse cell of its centre (false: each row in its own particle's cell)") \
  X(int, amg_reuse, 10, "-", at_least(1), "amg: solves that may share one multigrid hierarchy")                  \
  X(int, solver_max_iterations, 5000, "-", above(0), "iteration limit of cg")                                     \
  X(Vec3, body_force, Vec3::Zero(), "m/s^2", finite(), "extra acceleration (a pressure-gradient stand-in for channel flows)") \
  X(double, max_speed, 100.0, "m/s", positive(), "a particle faster than this fails the step (NumericalError)")  \
  X(double, max_step_motion, 1.0, "l0", positive(),                                                                \
    "a fluid particle that moves farther than this in one step fails the step (NumericalError)")                  \
  X(bool, yield_projection, false, "-", any(),                                                                     \
    "plugs: connected unyielded Bingham fluid (yield stress > 0, pre-yield branch at the viscous predictor's shear rate) " \
    "moves rigidly, at rest where it touches a fixed no-slip wall (docs/rheology.md, issue 10)")                \
  X(std::string, plug_rate, "predictor", "-", one_of("predictor|velocity"),                                        \
    "yield_projection: the shear rate the law of a yield-stress material reads: of the last viscous predictor u* or of the velocity u^n") \
  X(std::string, yield_solver, "regularised", "-", one_of("regularised|alg2"),                                  \
    "Bingham materials: the bi-viscosity law (regularised) or the augmented-Lagrangian yield step ALG2 (docs/rheology.md)") \
  X(double, alg2_penalty, 0.0, "Pa s", at_least(0), "ALG2: the augmentation r; 0: the plastic viscosity")         \
  X(int, alg2_iterations, 10, "-", closed(1, 500), "ALG2: iterations (viscous solve, local projection, multiplier) per step") \
  X(bool, alg2_multiplier_projection, false, "-", any(),                                                          \
    "ALG2: each step the multiplier is replaced by its least-squares part eps(phi) in the range of the strain operator (same force, no odd-even stress modes)") \
  X(bool, alg2_balanced_weights, false, "-", any(),                                                             \
    "ALG2: symmetric pair weights with a zero first moment at every interior fluid particle (a global solve per step), so that the divergence of a uniform stress is (nearly) zero on sheared neighbourhoods (docs/rheology.md, \"Session 22\")") \
  X(double, alg2_stabilisation, 1.0, "-", closed(0, 100),                                                            \
    "ALG2: theta of the jump term s J u, s = theta r, that damps the odd-even velocity modes the strain rate cannot see and leaves linear (rigid) motion alone; above 1 it also slows the sheared rows' breakup (docs/rheology.md, \"Session 23\")") \
  X(std::string, viscosity_rate, "lagged", "-", one_of("lagged|extrapolated"),                                      \
    "shear rate of the rheology stage: of u^n (lagged) or of u^n + (dt/dt_prev)(u^n - u^(n-1)) (docs/method.md, \"Viscosity at the new velocity\")") \
  X(int, viscosity_passes, 1, "-", closed(1, 50),                                                                   \
    "Picard passes on the viscosity: after a viscous solve the law is evaluated again at the shear rate of u* and the solve repeated, up to this many solves") \
  X(double, viscosity_pass_tolerance, 0.0, "-", closed(0, 1e-2),                                                   \
    "relative residual of the viscous solves of all Picard passes but the last (warm-started from the last u*); 0: the viscous step's") \
  X(double, viscosity_pass_change, 0.0, "-", at_least(0),                                                          \
    "Picard passes stop once the viscosity changes by less than this (max |eta' - eta| / eta over the fluid); 0: all viscosity_passes") \
  X(int, threads, 0, "-", closed(0, 512), "OpenMP threads, 0 = the OpenMP default (all cores; docs/benchmarks.md)")

inline constexpr ParamAlias kSceneAliases[] = {{"tolerance", "solver_tolerance"},
                                               {"max_iterations", "solver_max_iterations"}};

struct SceneDef {
  SCC_SCENE_PARAMETERS(SCC_PARAM_MEMBER)
  bool periodic[3] = {false, false, false};  // periodic along an axis
  Vec3 periodic_lo{0, 0, 0};                 // m, period bounds for periodic axes; the length must
  Vec3 periodic_hi{0, 0, 0};                 // exceed 3 re_laplacian l0

  SCC_PARAM_REGISTRY(SCC_SCENE_PARAMETERS)  // registry(), visit(d, f)
};

struct MaterialDef {
  std::string name;         // unique, non-empty
  double density = 1000;    // kg/m^3, in [0.01, 1e5]
  rheology::Law law = rheology::Newtonian{};
};

// How the fluid meets a wall.
enum class WallSlip : std::int8_t {
  no_slip,    // wall velocity imposed in the viscous term
  free_slip,  // no tangential stress: wall particles left out of the viscous term
  murata,     // Eq. 18 (Murata and Suzuki 1987): tau_s = tau_sy + eta_s v above tau_sy, stick below
};

// A round bar: axis segment a -> b and radius (the rebars of scene:rebars, the restraint's bars).
struct RebarAxis {
  Vec3 a{0, 0, 0}, b{0, 0, 0};  // axis end points, m
  double radius = 0.005;        // m, > 0
};

struct WallDef {
  std::string name;           // unique, non-empty
  WallSlip slip = WallSlip::no_slip;
  double slip_viscosity = 0;  // eta_s, Pa s/m (stress per slip velocity), >= 0 (murata)
  double slip_yield = 0;      // tau_sy, Pa, >= 0 (murata)
  // A moving wall (the L-box gate) can slide into a slot: its particles inside this box take no
  // part in anything (density, pressure, viscosity). Empty box (lo == hi) = none.
  Aabb hidden_region;
  // Keep fluid at least 0.3 l0 above the wall surface, measured along the wall particles' normals
  // (fluid can slip between the wall particles of a lattice, through gaps the collision guard
  // leaves open). Off for bars: a bar one particle thick has no meaningful normal.
  bool surface_guard = true;
  // Distance (m) from this wall's particles at which fluid touching the wall sits; 0 means l0 (a
  // lattice wall). A bar thinner than l0, sampled as one line on its axis, has R + l0/2. The
  // collision guard acts at collision_distance times it.
  double contact = 0;
  // The round bars this wall's particles sample (scene:rebars; empty: any other wall). A bar wall
  // meets the fluid through its geometry: in the viscous step (no-slip) the bar term of
  // scc/mps/bar.hpp, from the distance to the axis, replaces the sum over its particles, and fluid
  // is kept R + 0.3 l0 off the axis (docs/method.md, "Bars"). Its particles stay in the number
  // density and the PPE. In 2D only bars across the plane (discs) have the bar term; a wall with a
  // bar lying in the plane (a strip) keeps the particle treatment for all its bars.
  std::vector<RebarAxis> bars;
};

// Boundary particles as produced by the geometry library: one entry per particle.
struct BoundaryParticles {
  std::vector<Vec3> position;     // m
  std::vector<Vec3> normal;       // unit, pointing into the fluid
  std::vector<std::int8_t> layer; // 1 = wall, 2.. = dummy
};

// Rebar restraint (paper Eq. 17): fluid "in the interval of rebars" -- within `reach` of a bar's
// axis -- gets the extra normal stress -a g^2 + b g (g capped at gamma_f), where g is the shear
// strain accumulated since the particle entered the interval (reset to 0 when it leaves).
struct RebarRestraintDef {
  rheology::RebarRestraint law;  // a, b (Pa), gamma_f (-)
  double reach = 0;              // m, > radius: distance from a bar axis within which the restraint acts
  std::vector<RebarAxis> bars;
  int wall = -1;                 // the wall of these bars (-1: none): once it is taken away
                                 // (Scene::remove_wall) the restraint no longer acts
};

// Scripted motion of a wall: displacement from its initial position as a function of time.
using WallMotion = std::function<Vec3(double t)>;

struct StepReport {
  long step = 0;
  double time = 0;        // s, after the step
  double dt = 0;          // s, of the step
  int viscosity_iterations = 0;
  double viscosity_residual = 0;
  double alg2_change = 0;  // Pa: ALG2, largest multiplier change of the last iteration
  double alg2_uniform_force = 0;  // -: ALG2, largest l0 |A_i + sum b_k| (the adjoint divergence's force per unit uniform stress, interior fluid)
  int pressure_iterations = 0;
  double pressure_residual = 0;
  int collisions = 0;     // pairs pushed apart by the collision guard + particles put back off a wall surface
  int surface_particles = 0;
  int cavity_particles = 0;  // surface_open_count: fluid particles of closed cavities, kept in the PPE
  bool neighbour_rebuild = false;  // the neighbour lists were rebuilt in this step
  int removed = 0;        // fluid particles that went over the top of the formwork, taken out
  int poured = 0;         // fluid particles poured by inlets after the step
  int drained = 0;        // fluid particles taken out by outlets after the step
  int rejected = 0;       // attempts of this step rejected before it succeeded (dt halved each time)
  // m/s^2: the step's local error estimate per unit step, dt |a(n+1/2) - a(n-1/2)| / (dt + dt_prev),
  // rms over the fluid (0 in a first step, and without dt_error_tolerance); the adaptive step reads it.
  double dt_error = 0;
  double max_speed = 0;   // m/s, fluid, after the step
  double kinetic_energy = 0;  // J (per metre depth in 2D)
  // Seconds spent per stage in this step.
  double t_neighbours = 0, t_rheology = 0, t_viscosity = 0, t_pressure = 0, t_other = 0;
};

// The run parameters (keys of scene:run{...}), declared like SCC_SCENE_PARAMETERS.
#define SCC_RUN_PARAMETERS(X)                                                                                     \
  X(double, t_end, 1.0, "s", positive(), "end time")                                                               \
  X(std::string, stop, "time", "-", one_of("time|rest|steady|still"),                                              \
    "\"rest\": stop once the kinetic energy per unit mass < rest_energy (not before rest_min_time); \"steady\": "  \
    "once the probes' rates over steady_window are below steady_rate; \"still\": once, over a window of "          \
    "still_window, no fluid particle moved more than still_displacement and at most still_yielded of the "          \
    "yield-stress fluid is yielded at the window's end (not before rest_min_time)")                                \
  X(double, rest_energy, 1e-6, "J/kg", positive(), "rest threshold of the mean 0.5 |u|^2")                      \
  X(double, rest_min_time, 0.0, "s", at_least(0), "stop = \"rest\" or \"still\": no stop before this time (the first still window starts there)") \
  X(double, still_window, 1.0, "s", positive(), "stop = \"still\": the length of a rest window (windows follow each other)") \
  X(double, still_displacement, 0.1, "l0", positive(),                                                            \
    "stop = \"still\": largest displacement of any fluid particle over a window that counts as at rest, in particle spacings") \
  X(double, still_yielded, 0.01, "-", at_least(0),                                                                \
    "stop = \"still\": largest share of the fluid with a yield stress on its yielded branch that counts as at rest") \
  X(double, steady_window, 2.0, "s", positive(), "stop = \"steady\": the window of probe rows the rates are fitted over") \
  X(double, steady_rate, 1e-3, "1/s", positive(),                                                                  \
    "stop = \"steady\": largest |least-squares rate| of every steady column (in its unit per s) that counts as steady") \
  X(double, steady_after, 0.0, "s", at_least(0), "stop = \"steady\": rows before this time are not used")          \
  X(std::string, steady_columns, "", "-", any(),                                                                   \
    "stop = \"steady\": probe columns watched, comma-separated (empty: every probe column); NaN counts as 0")     \
  X(long, max_steps, -1, "-", any(), "stop after this many steps (< 0: no limit; sccflow --max-steps N caps it)")  \
  X(std::string, output, "", "-", any(), "HDF5 file (an XDMF file beside it); empty = none; parent directories are created") \
  X(std::string, case_name, "case", "-", any(), "name in the metadata (under sccflow: the script's file name)")  \
  X(double, output_every, 0.1, "s", positive(), "simulated time between frames")                                  \
  X(bool, progress, true, "-", any(), "progress line on stderr (sccflow --quiet turns it off)")                   \
  X(double, progress_every, 1.0, "s", positive(), "wall-clock time between progress lines")                \
  X(std::string, checkpoint_file, "", "-", any(),                                                                  \
    "checkpoint (HDF5) written on the schedule below and at the end of the run; empty = none")                     \
  X(double, checkpoint_every, 0.0, "s", at_least(0), "simulated time between checkpoints (0: not by simulated time)") \
  X(double, checkpoint_wall_every, 0.0, "s", at_least(0), "wall-clock time between checkpoints (0: not by wall time)") \
  X(std::string, on_fault, "retry", "-", one_of("retry|stop"),                                                    \
    "a failed step (solver, NaN, runaway or jumping particle): retry it with half the dt (up to the scene's "      \
    "max_retries) or stop at once; either way a run that stops writes its last good state as a frame")            \
  X(std::string, restart, "", "-", any(),                                                                          \
    "continue from this checkpoint (sccflow --restart FILE): the first run reads it, runs it finished are skipped") \
  X(std::string, stage, "", "-", any(), "name of this run as a stage of a sequence, in the metadata (empty: \"stage N\")") \
  X(bool, append, false, "-", any(),                                                                               \
    "write on in the output file of the scene's previous run (one HDF5 sequence over the stages; docs/casting.md)")

inline constexpr ParamAlias kRunAliases[] = {{"every", "output_every"}};

struct RunDef {
  SCC_RUN_PARAMETERS(SCC_PARAM_MEMBER)
  std::vector<std::pair<std::string, std::string>> parameters;  // written into the run metadata

  SCC_PARAM_REGISTRY(SCC_RUN_PARAMETERS)  // registry(), visit(d, f)
};

struct RunReport {
  long steps = 0;
  double time = 0;         // simulated, s
  double wall_time = 0;    // s
  std::string stop_reason; // "time", "rest", "steady", "still", "steps", "callback"
  int frames = 0;
  std::string output;      // HDF5 path written, if any
  long viscosity_iterations = 0, pressure_iterations = 0;  // totals
  long rejected = 0;       // step attempts rejected and retried with a smaller dt
  long neighbour_builds = 0;  // steps that rebuilt the neighbour lists
  long removed = 0;           // fluid particles taken out of the run (went over the formwork's top)
  long poured = 0;            // fluid particles poured by inlets in the run
  long drained = 0;           // fluid particles taken out by outlets in the run
  std::string stage;          // the stage name (RunDef::stage or "stage N")
  double t_neighbours = 0, t_rheology = 0, t_viscosity = 0, t_pressure = 0, t_other = 0;
  std::vector<std::string> probe_columns;     // "t" and the probe columns (empty: no probes)
  std::vector<std::vector<double>> probe_rows;  // one row per sample, in the columns' order
  std::string probes_csv;                     // CSV written, if any
  long checkpoints = 0;                       // checkpoints written
  bool restarted = false;                     // continued from a checkpoint (or skipped: finished there)
  double steady_since = std::numeric_limits<double>::quiet_NaN();  // stop = "steady": start of the steady window, s
  std::vector<double> steady_rates;           // stop = "steady": the last fitted rates, per watched column
  // stop = "still": the last window judged (since this run or its restart): start, the largest
  // displacement of a fluid particle over it (in l0) and the yielded share at its end; NaN: none.
  double still_since = std::numeric_limits<double>::quiet_NaN();
  double still_displacement = std::numeric_limits<double>::quiet_NaN();
  double still_yielded = std::numeric_limits<double>::quiet_NaN();
};

// Called after every step; return false to stop the run.
using StepCallback = std::function<bool(const StepReport&)>;

// A probe series of a run: sampled at the run's start, every `every` seconds of simulated time and
// at its end; the rows are part of the run's state (a continued run keeps them) and are written to
// `csv` (if not empty) as they come.
struct ProbeSpec {
  double every = 0;                            // s, > 0
  std::vector<std::string> columns;            // names, without the leading "t"
  std::string csv;                             // CSV file, empty = none
  std::function<std::vector<double>()> sample; // one value per column, at the present state
};

class Scene {
 public:
  explicit Scene(const SceneDef& def);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  const SceneDef& def() const;

  int add_material(const MaterialDef& def);           // returns the material id
  int material_id(const std::string& name) const;     // -1 if unknown
  int add_wall(const WallDef& def, const BoundaryParticles& particles);  // returns the wall id
  int wall_id(const std::string& name) const;         // -1 if unknown
  void set_wall_motion(int wall, WallMotion motion);
  // Restraint between bars (the bars' particles are added as a wall separately). Returns its id.
  int add_rebar_restraint(const RebarRestraintDef& def);
  // Adds fluid particles of a material with an initial velocity. Throws ConfigError if a position
  // is not finite, or if it lies closer than 0.5 l0 to an existing particle (overlap).
  void add_fluid(int material, std::span<const Vec3> positions, const Vec3& velocity = Vec3::Zero());
  // Adds fluid particles of a material bound into one rigid body (a coarse-aggregate particle of
  // DPMP / SI/DPMP: a cluster of elementary particles). In every operator they are fluid particles
  // of their material; after each step the body takes their total momentum and angular momentum
  // and moves them rigidly (passively moving solid, PMS). Returns the body id. The same checks as
  // add_fluid.
  int add_body(int material, std::span<const Vec3> positions, const Vec3& velocity = Vec3::Zero());
  long body_count() const;
  // Centre of mass (m) and velocity (m/s) of a body.
  Vec3 body_centre(int body) const;
  Vec3 body_velocity(int body) const;
  Vec3 body_angular_velocity(int body) const;

  // Casting (sim/casting.cpp, docs/casting.md): allowed before the first run and between runs, not
  // while a run is going (ConfigError).
  int add_inlet(const InletDef& def);                 // returns the inlet id
  int inlet_id(const std::string& name) const;        // -1 if unknown
  int inlet_count() const;
  const InletDef& inlet(int id) const;
  void set_inlet(int id, const InletDef& def);        // a changed definition (same name)
  InletTotals inlet_totals(int id) const;
  int add_outlet(const OutletDef& def);               // returns the outlet id
  int outlet_id(const std::string& name) const;       // -1 if unknown
  int outlet_count() const;
  const OutletDef& outlet(int id) const;
  OutletTotals outlet_totals(int id) const;
  // Takes a wall's particles out of a scene that has started (a gate or a form panel taken away
  // between stages). Returns the fluid particles within 1.5 l0 of its first layer (what rested on
  // it); with warn, a count > 0 is also reported on stderr. Refused for a wall with bars' restraint.
  long remove_wall(int wall, bool warn = true);
  bool wall_removed(int wall) const;
  // Lattice points with no fluid particle within `radius` (m): the unfilled part of a region
  // given as its lattice points (scene:lattice_points), for voids behind bars or in corners.
  long unfilled(std::span<const Vec3> points, double radius) const;
  double fluid_volume() const;  // fluid particles x l0^dim (m^3; m^2 in 2D)
  // Fill level at a horizontal position: of the fluid particles within `radius` of the vertical line
  // through `where`, from the lowest one up while each next one is at most `gap` (m) higher, the
  // last one's height plus l0/2 (a falling stream above the concrete is not counted). NaN if none.
  double fill_level(const Vec3& where, double radius, double gap) const;

  // Makes the scene ready: n0 and lambda from an ideal lattice, neighbour structure, fields.
  // Called by step() and run() on first use; throws ConfigError on an empty scene.
  void initialize();

  StepReport step();
  RunReport run(const RunDef& def, const StepCallback& on_step = {}, const ProbeSpec* probes = nullptr);
  // Writes the whole state (particles, walls, bodies, clock, the run in progress) to an HDF5 file,
  // atomically (a temporary file renamed). Scene::run writes them on RunDef's checkpoint schedule.
  void write_checkpoint(const std::string& path) const;

  double time() const;
  long steps() const;
  const Particles& particles() const;

  // Probes (fluid particles only).
  // Free-surface height at a horizontal position: the highest fluid particle within `radius` of the
  // vertical line through `where` (its "up" coordinate ignored), plus l0/2. NaN if none.
  double surface_height(const Vec3& where, double radius) const;
  struct BoxStats { long count = 0; double mean = 0; };
  // Count and mean of a field ("pressure", "speed", "vx", "vy", "vz", "viscosity", "shear_rate",
  // "shear_strain", "density") over fluid particles inside the box; material = -1 for all.
  BoxStats box_stats(const Aabb& box, const std::string& field, int material = -1) const;
  double kinetic_energy() const;  // J (per metre in 2D)
  // Furthest fluid particle along `axis` (0, 1, 2) in direction sign (+1 or -1), plus l0/2.
  double flow_front(int axis, int sign) const;

  // Model constants computed at initialize().
  double n0_density() const;
  double n0_laplacian() const;
  double lambda() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace scc
