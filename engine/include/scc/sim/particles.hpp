#pragma once
// Particle storage as a structure of arrays, and the field registry: the one place where a
// particle field is declared (SCC_PARTICLE_FIELDS below). Storage (resize, append, erase,
// permute), output frames, checkpoints, probes and Lua's scene:field all read the registry, so a
// new field is one line there.
//
// Layout and rationale: the hot loops (neighbour sums, matrix assembly) stream position, kind and
// one or two scalar fields, so each field is its own array; a particle struct would drag all
// fields through the cache. Vec3 fields are 24 bytes, scalars 8, flags 1: about 260 bytes per
// particle with the rheology and scratch fields. Rejected: Eigen 3xN matrices (no gain for the
// gather-heavy neighbour loops, clumsier resizing), per-particle objects (virtual calls in hot
// loops), a runtime map name -> array (an indirection in every kernel; the registry is resolved at
// compile time and kernels use the named arrays).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "scc/core/types.hpp"

namespace scc {

// What a field is to the time step.
enum class FieldRole : std::uint8_t {
  constant,  // set when the particle is made, never changed by the step; a checkpoint holds it
  state,     // evolved by the step (the next step reads it); a checkpoint holds it; a rejected
             // step restores it
  derived,   // recomputed from the state every step (kept for output, probes and the next stage)
  scratch,   // working arrays of one step; never written anywhere
};

// When a field is written into the output frames.
enum class FieldOutput : std::uint8_t {
  always,
  rheology,  // when some material law is not Newtonian
  bodies,    // when the scene has rigid bodies
  never,
};

// How an integer field reads outside the engine (frames and Lua).
enum class FieldCode : std::uint8_t {
  plain,
  one_based,         // stored 0-based with -1 for none; read as 1-based with 0 for none
  material_or_wall,  // frames: fluid gives its material id, boundary -1 - its wall id
};

struct FieldInfo {
  std::string_view name;  // also the dataset name in frames and the name in scene:field
  std::string_view unit;  // SI unit, "-" for a number without one
  FieldRole role;
  FieldOutput output;
  FieldCode code;
  std::string_view doc;   // one line: meaning and range
};

// X(type, name, initial value, unit, role, output, code, doc)
// Order matters only for the order of datasets in a frame.
#define SCC_PARTICLE_FIELDS(X)                                                                                     \
  X(Vec3, position, Vec3::Zero(), "m", state, always, plain, "position")                                           \
  X(Vec3, velocity, Vec3::Zero(), "m/s", state, always, plain, "velocity")                                         \
  X(double, pressure, 0.0, "Pa", state, always, plain,                                                             \
    "pressure of the last PPE (free surface 0; the next step's predictor and normal stress read it)")              \
  X(ParticleKind, kind, ParticleKind::fluid, "-", constant, always, plain, "0 fluid, 1 wall, 2 dummy")             \
  X(std::int32_t, material, -1, "-", constant, always, material_or_wall, "fluid: material id; boundary: -1")       \
  X(std::int64_t, id, -1, "-", constant, always, plain,                                                            \
    "stable particle id, >= 0, unique in the scene, kept when particles are reordered or removed")                 \
  X(std::int8_t, surface, 0, "-", state, always, plain, "1 on the free surface (Dirichlet p = 0); 2 a dry wall particle (out of the PPE, no flux)")            \
  X(double, number_density, 0.0, "-", derived, always, plain, "n_i at the predicted positions, re_density")        \
  X(double, viscosity, 0.0, "Pa s", derived, always, plain, "effective viscosity of the particle's law, > 0")     \
  X(std::int32_t, body, -1, "-", constant, bodies, one_based, "fluid in a rigid body (a CA particle): body id")    \
  X(double, shear_rate, 0.0, "1/s", derived, rheology, plain, "gamma_dot = sqrt(2 D:D), >= 0")                     \
  X(double, shear_strain, 0.0, "-", state, rheology, plain, "gamma_i, accumulated while yielded, >= 0")             \
  X(double, preyield_viscosity, 0.0, "Pa s", derived, rheology, plain, "viscosity of the law's pre-yield branch") \
  X(std::int8_t, branch, 0, "-", derived, rheology, plain, "rheology::Branch of the last evaluation")              \
  X(double, normal_stress, 0.0, "Pa", derived, rheology, plain, "sigma_n used by the law, incl. rebar restraint")  \
  X(double, restraint_strain, 0.0, "-", state, rheology, plain,                                                    \
    "shear strain since entering a rebar interval (Eq. 17), >= 0")                                                 \
  X(double, predictor_shear_rate, 0.0, "1/s", state, never, plain,                                               \
    "yield_projection: gamma_dot of the viscous predictor u* (last step), which the law of a plug material reads") \
  X(Vec3, rest_anchor, Vec3::Zero(), "m", derived, never, plain,                                                  \
    "run stop = \"still\": the position at the start of the rest window in progress (the run's, not the step's)") \
  X(Vec3, yield_multiplier_d, Vec3::Zero(), "Pa", state, never, plain,                                          \
    "yield_solver = alg2: the multiplier lambda (the yield part of the deviatoric stress), xx, yy, zz; |lambda| ~ tau_y") \
  X(Vec3, yield_multiplier_s, Vec3::Zero(), "Pa", state, never, plain,                                          \
    "yield_solver = alg2: the multiplier lambda, xy, yz, zx")                                                     \
  X(Vec3, velocity_old, Vec3::Zero(), "m/s", state, never, plain,                                                  \
    "u^(n-1), the velocity at the start of the last step (viscosity_rate = extrapolated); a new particle: its velocity") \
  X(std::int32_t, plug, -1, "-", derived, never, one_based,                                                        \
    "fluid in a plug of unyielded yield-stress fluid moved rigidly this step (yield_projection): plug id")         \
  X(std::int32_t, wall, -1, "-", constant, never, plain, "boundary: wall id; fluid: -1")                           \
  X(Vec3, normal, Vec3::Zero(), "-", constant, never, plain, "boundary: unit normal into the fluid; fluid: 0")     \
  X(std::int8_t, layer, 0, "-", constant, never, plain,                                                            \
    "boundary: 1 = wall, 2.. = dummy (depth (layer - 1/2) l0); fluid: 0")                                          \
  X(double, density, 0.0, "kg/m^3", constant, never, plain, "fluid: material density; boundary: the PPE's wall density") \
  X(std::uint8_t, active, 1, "-", derived, never, plain, "0 for a wall particle hidden in its slot")               \
  X(Vec3, u_star, Vec3::Zero(), "m/s", scratch, never, plain, "velocity after the viscous step")                   \
  X(Vec3, r_star, Vec3::Zero(), "m", scratch, never, plain, "predicted position")                                \
  X(Vec3, x_list, Vec3::Zero(), "m", scratch, never, plain, "position when the neighbour lists were built")

struct Particles {
#define SCC_FIELD_MEMBER(type, name, init, unit, role, output, code, doc) std::vector<type> name;
  SCC_PARTICLE_FIELDS(SCC_FIELD_MEMBER)
#undef SCC_FIELD_MEMBER

  // The registry, in declaration order.
  static std::span<const FieldInfo> fields();
  static const FieldInfo* find(std::string_view name);  // nullptr if unknown

  // Calls f(info, array) for every field (array is the std::vector of the field's type).
  template <class F>
  void visit(F&& f) {
    std::size_t k = 0;
#define SCC_FIELD_VISIT(type, name, init, unit, role, output, code, doc) f(fields()[k++], name);
    SCC_PARTICLE_FIELDS(SCC_FIELD_VISIT)
#undef SCC_FIELD_VISIT
  }
  template <class F>
  void visit(F&& f) const {
    std::size_t k = 0;
#define SCC_FIELD_VISIT(type, name, init, unit, role, output, code, doc) f(fields()[k++], name);
    SCC_PARTICLE_FIELDS(SCC_FIELD_VISIT)
#undef SCC_FIELD_VISIT
  }

  std::size_t size() const { return position.size(); }
  // Every field to n entries; new entries take the field's initial value (ids are given by append).
  void resize(std::size_t n);
  // Adds n particles at the end with their initial values and fresh ids; returns the first index.
  std::size_t append(std::size_t n);
  // Removes the particles with remove[i] != 0, keeping the order of the rest; returns old -> new
  // index (-1 for a removed particle).
  std::vector<std::int32_t> erase(std::span<const std::uint8_t> remove);
  // Reorders every field: new index k holds the particle that was at order[k] (a permutation).
  void permute(std::span<const std::int32_t> order);

  // Copies the fields of one role from `from` (same particle count) into this store; arrays keep
  // their capacity, so a copy per step allocates nothing after the first.
  void copy_fields(const Particles& from, FieldRole role);

  std::int64_t next_id = 0;  // the id the next appended particle gets
};

// A per-particle number by name, for probes and scripts: any registry field that is not a vector
// and not scratch, a component of a vector field ("vx", "vy", "vz" of velocity; "x", "y", "z" of
// position), "speed" (|velocity|) or "count" (1). FieldCode::one_based applies (body numbers).
class FieldReader {
 public:
  // Throws ConfigError "<where>: expected one of <names>, got "<name>"" for an unknown name.
  FieldReader(const Particles& p, std::string_view name, std::string_view where);
  double operator()(std::size_t i) const;
  bool integer() const { return integer_; }
  // The names a FieldReader takes, comma-separated, and the names of the vector fields.
  static std::string names();
  static std::string vector_names();

 private:
  enum class Source : std::uint8_t { f64, i8, u8, i32, i64, kind, component, norm, one };
  const Particles* p_;
  const FieldInfo* info_ = nullptr;
  const void* data_ = nullptr;
  Source src_ = Source::one;
  int axis_ = 0;
  bool integer_ = false;
};

// A scalar or integer field's value as read outside the engine, with its FieldCode applied
// (`frame`: as written into output frames).
template <class T>
double encoded(const FieldInfo& f, const Particles& p, std::size_t i, const T& v, bool frame) {
  double x;
  if constexpr (std::is_enum_v<T>) x = static_cast<double>(static_cast<std::underlying_type_t<T>>(v));
  else x = static_cast<double>(v);
  if (f.code == FieldCode::one_based) return x + 1;
  if (f.code == FieldCode::material_or_wall && frame && p.kind[i] != ParticleKind::fluid) return -1.0 - p.wall[i];
  return x;
}

}  // namespace scc
