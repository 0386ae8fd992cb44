#pragma once
// Basic types shared by every part of sccflow.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace scc {

using Vec3 = Eigen::Vector3d;   // 2D scenes use x, y and keep z = 0
using Mat3 = Eigen::Matrix3d;

// What a particle is. Wall particles (first boundary layer) take part in the pressure solve;
// dummy particles (layers 2 and 3) only complete the number density near walls.
enum class ParticleKind : std::int8_t { fluid = 0, wall = 1, dummy = 2 };

// Axis-aligned bounds.
struct Aabb {
  Vec3 lo{0, 0, 0};
  Vec3 hi{0, 0, 0};
};

}  // namespace scc
