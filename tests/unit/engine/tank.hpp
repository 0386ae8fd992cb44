#pragma once
// A 2D open tank for the engine tests: three layers of boundary particles around x in [0, wx l0],
// below y = 0 and up to y = wy l0, on the lattice (i + 1/2) l0, normals into the tank, layer 1 the
// wall row and 2, 3 the dummy rows.
#include <algorithm>
#include <cstdint>

#include "scc/sim/scene.hpp"

namespace scc::test {

inline BoundaryParticles open_tank_walls(int wx, int wy, double l0) {
  BoundaryParticles w;
  for (int i = -3; i < wx + 3; ++i)
    for (int j = -3; j < wy; ++j) {
      if (i >= 0 && i < wx && j >= 0) continue;
      w.position.emplace_back((i + 0.5) * l0, (j + 0.5) * l0, 0.0);
      w.normal.push_back(Vec3(i < 0 ? 1.0 : (i >= wx ? -1.0 : 0.0), j < 0 ? 1.0 : 0.0, 0.0).normalized());
      const int dx = i < 0 ? -i : (i >= wx ? i - wx + 1 : 0), dy = j < 0 ? -j : 0;
      w.layer.push_back(static_cast<std::int8_t>(std::max(dx, dy)));
    }
  return w;
}

}  // namespace scc::test
