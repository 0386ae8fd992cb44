// Neighbour-build benchmark (not a ctest): seconds per build and per particle of
// mps::NeighbourList::build on a jittered lattice (jitter +-0.15 l0 per axis), with the engine's
// radii (list 3.3 l0, near sub-list 2.3 l0: re_laplacian 3.1 and re_density 2.1 plus the 0.2 l0
// skin), every tenth particle a wall that gets its list in the second pass (as walls near fluid
// do), and a hash of every list, so that two builds of the engine can be shown to give the same
// lists.
//   build/tests/bench_neighbours [--side 39] [--dim 3] [--threads 1] [--repeat 5] [--order lattice|shuffled]
// "lattice": the particles numbered row by row (a fill's order); "shuffled": in random order
// (a scene whose order has been mixed by the flow). Best of `repeat` builds.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "scc/mps/neighbours.hpp"

using scc::Vec3;
using scc::mps::Domain;
using scc::mps::NeighbourList;

int main(int argc, char** argv) {
  int side = 39, dim = 3, threads = 1, repeat = 5;
  std::string order = "shuffled";
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a];
    if (k == "--side") side = std::atoi(argv[a + 1]);
    else if (k == "--dim") dim = std::atoi(argv[a + 1]);
    else if (k == "--threads") threads = std::atoi(argv[a + 1]);
    else if (k == "--repeat") repeat = std::atoi(argv[a + 1]);
    else if (k == "--order") order = argv[a + 1];
    else {
      std::fprintf(stderr, "bench_neighbours: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  if (side < 2 || (dim != 2 && dim != 3) || threads < 1 || repeat < 1 || (order != "lattice" && order != "shuffled")) {
    std::fprintf(stderr, "bench_neighbours: --side >= 2, --dim 2|3, --threads >= 1, --repeat >= 1, --order lattice|shuffled\n");
    return 2;
  }
  omp_set_num_threads(threads);
  const double l0 = 0.005;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  std::vector<Vec3> pos;
  const int layers = dim == 3 ? side : 1;
  for (int z = 0; z < layers; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x)
        pos.emplace_back((x + jitter(rng)) * l0, (y + jitter(rng)) * l0, dim == 3 ? (z + jitter(rng)) * l0 : 0.0);
  if (order == "shuffled") std::shuffle(pos.begin(), pos.end(), rng);
  const std::size_t n = pos.size();
  std::vector<std::uint8_t> query(n, 1), target(n, 1), second(n, 0);
  for (std::size_t i = 0; i < n; i += 10) query[i] = 0, second[i] = 1;
  NeighbourList nl;
  const Domain domain;
  const double radius = 3.3 * l0, near = 2.3 * l0;
  double best = 1e300;
  for (int r = 0; r <= repeat; ++r) {  // the first build sizes the buffers: not timed
    const auto t0 = std::chrono::steady_clock::now();
    nl.build(pos, query, target, radius, domain, second, near);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r > 0) best = std::min(best, s);
  }
  unsigned long long hash = 0;
  std::size_t near_pairs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto j : nl.of(i)) hash = hash * 1000003ull + static_cast<unsigned long long>(j);
    for (const auto j : nl.near(i)) hash = hash * 31ull + static_cast<unsigned long long>(j), ++near_pairs;
  }
  std::printf("%dD %s, %zu particles, %d thread(s): %zu pairs, %zu near; build %.4f s, %.3f us per particle; lists hash %016llx\n",
              dim, order.c_str(), n, threads, nl.pairs(), near_pairs, best, best / double(n) * 1e6, hash);
  return 0;
}
