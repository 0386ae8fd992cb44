#pragma once
// Casting sequences (docs/casting.md): inlets that pour fluid into a running scene, outlets that
// take it out, and the totals a script follows a cast with. The definitions are the script's (a
// case builds them again on a restart); the totals are part of the simulation's state and of its
// checkpoints (sim/scene_impl.hpp, InletState and OutletState).
#include <functional>
#include <string>

#include "scc/core/types.hpp"

namespace scc {

// The exit of a nozzle or hose end.
enum class InletShape : std::int8_t {
  disc,       // radius; in 2D a segment of length 2 radius across the direction
  rectangle,  // width x depth across the direction; in 2D a segment of length width
};

// An inlet pours `material` through its exit at `rate`: after each accepted step the volume owed
// (rate x dt, summed) is paid in whole layers of particles placed on the exit's lattice points
// that are free (no particle within 0.95 l0), each with velocity speed x direction. The exit's
// lattice: the scene's lattice across an axis-aligned direction (so a moving hose drops particles
// in the scene's columns), the exit's own square lattice of spacing l0 otherwise.
//
// Two-phase concrete (mortar with CA clusters) is meant to come as a second kind of emission: the
// free points of a layer are handed to one function (Scene::Impl::emit_layer) that now makes them
// all fluid of `material`; a two-phase inlet would split them there into clusters at the mix's
// fraction and mortar.
struct InletDef {
  std::string name;              // unique, non-empty
  int material = -1;             // material id (Scene::material_id)
  InletShape shape = InletShape::disc;
  Vec3 position{0, 0, 0};        // m, centre of the exit (when position_fn is empty)
  Vec3 direction{0, 0, -1};      // flow direction, any length > 0 (normalised); in 2D z = 0
  double radius = 0.02;          // m, > 0: disc
  double width = 0.04;           // m, > 0: rectangle, across the direction
  double depth = 0.04;           // m, > 0: rectangle (3D), across the direction and the width
  Vec3 width_axis{0, 0, 0};      // rectangle (3D): the width's direction; 0 = the first scene
                                 // axis across the direction
  Vec3 lattice_origin{0, 0, 0};  // m, the scene's lattice: points at origin + (i + 1/2) l0
  double rate = 0.001;           // m^3/s (m^2/s in 2D), >= 0, finite
  double speed = 0;              // m/s, >= 0: exit speed; 0 = rate / exit area (plug flow)
  bool on = true;                // off: pours nothing
  double start = 0;              // s: pours from this time ...
  double stop = 1e300;           // s: ... until this one (> start)
  // Functions of the simulated time; empty = the constant above. Called once per accepted step.
  std::function<Vec3(double t)> position_fn;  // m, exit centre
  std::function<double(double t)> rate_fn;    // m^3/s (m^2/s in 2D), >= 0
  std::function<bool(double t)> on_fn;        // pours while true
};

// An outlet takes out every fluid particle whose centre lies in `region` after each accepted step
// (an overflow, a drain), counting them. Particles of rigid bodies are left alone.
struct OutletDef {
  std::string name;   // unique, non-empty
  Aabb region;        // m, lo < hi on every scene axis (2D: x and y)
  int material = -1;  // only this material; -1 = every material
};

// Totals of an inlet, an outlet, and of the whole cast (volumes in m^3, in 2D m^2 per metre).
struct InletTotals {
  double poured = 0;    // volume emitted, particles x l0^dim
  long particles = 0;   // particles emitted
  double owed = 0;      // rate x time not yet emitted (less than one layer unless the exit is blocked)
  double asked = 0;     // rate x time summed
  double t_first = -1;  // s, first emission (-1: none yet)
  double t_last = -1;   // s, last emission
  // A blocked exit (fluid in front of it): the time it ended a step owing a whole layer or more
  // (a free exit pays every whole layer owed at once), and the most it owed (m^3). The pour is not
  // reduced, the owed volume is poured when the exit is free again, but it comes late.
  double blocked = 0;   // s
  double owed_max = 0;  // m^3 (m^2 in 2D)
};
struct OutletTotals {
  double volume = 0;
  long particles = 0;
};

}  // namespace scc
