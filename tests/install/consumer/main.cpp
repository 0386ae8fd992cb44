// A column of water in free fall for three steps, through the installed engine (scc::engine):
// the program of tests/install/consumer, built with find_package(sccflow) by ctest install.prefix.
#include <cstdio>
#include <vector>

#include <scc/sim/scene.hpp>

int main() {
  scc::SceneDef def;
  def.dim = 2;
  def.spacing = 0.01;              // m
  def.gravity = {0, -9.81, 0};     // m/s^2, up is +y in 2D
  def.threads = 1;
  scc::Scene scene(def);
  scc::MaterialDef water;
  water.name = "water";            // Newtonian, 1000 kg/m^3 (the defaults)
  int m = scene.add_material(water);
  std::vector<scc::Vec3> column;
  for (int j = 0; j < 4; ++j) column.emplace_back(0.005, 0.005 + 0.01 * j, 0.0);
  scene.add_fluid(m, column);
  scc::RunDef run;
  run.t_end = 1.0;
  run.max_steps = 3;
  run.progress = false;
  scc::RunReport report = scene.run(run);
  double y_low = 1.0;
  for (const scc::Vec3& x : scene.particles().position) y_low = x.y() < y_low ? x.y() : y_low;
  std::printf("falling_column: %ld steps, t = %.4g s, lowest particle at y = %.6f m (from 0.005)\n",
              report.steps, report.time, y_low);
  return (report.steps == 3 && y_low < 0.005) ? 0 : 1;
}
