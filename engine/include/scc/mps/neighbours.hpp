#pragma once
// Cell-list neighbour search into per-particle neighbour lists.
//
// Layout: per particle a start and a count into the index buffer of the thread that built its list
// (4 bytes per pair, no second copy). Pairs are stored for every "query" particle, pointing at any
// "target" particle within the radius (self excluded). Dummy boundary particles are targets but
// never queries, which saves their rows. Distances are not stored (the kernels recompute them from
// positions that move within a step; the list radius carries a skin for that). Rejected: storing
// r_ij (28 bytes per pair instead of 4: 700 MB at 200k particles and 125 neighbours).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "scc/mps/kernel.hpp"

namespace scc::mps {

class NeighbourList {
 public:
  // query[i] / target[i]: whether particle i asks for / can be a neighbour. Particles with
  // second[i] get a list too, but only if they are in a query particle's list (walls near fluid).
  void build(std::span<const Vec3> pos, std::span<const std::uint8_t> query,
             std::span<const std::uint8_t> target, double radius, const Domain& domain,
             std::span<const std::uint8_t> second = {}, double near_radius = 0);

  std::span<const std::int32_t> of(std::size_t i) const {
    return {buf_[owner_[i]].data() + start_[i], static_cast<std::size_t>(count_[i])};
  }
  // The pairs within near_radius at the build (all of of(i) if the build had none), in the order
  // of of(i): a sum over them equals the sum over of(i) of terms that vanish beyond near_radius.
  // (0 < near_radius < radius: each particle also gets this sub-list, for operators of shorter reach.)
  std::span<const std::int32_t> near(std::size_t i) const {
    if (near_buf_.empty()) return of(i);
    return {near_buf_[owner_[i]].data() + near_start_[i], static_cast<std::size_t>(near_count_[i])};
  }
  std::size_t pairs() const { return pairs_; }
  // Drops every entry j with drop[j] != 0 from every list, keeping the order (one pass over the
  // pairs, no search): for particles that left the scene's active set since the build.
  void drop_targets(std::span<const std::uint8_t> drop);
  // Changes whenever the lists do (build, drop_targets): what is derived from them can be kept
  // until it changes.
  std::uint64_t generation() const { return generation_; }
  // A renumbering (order[k] = the particle to put at k): the particles by group, each group's in
  // the cell order of a build of this radius (cells z-major, then y, then x; a cell's particles in
  // index order), then those of group kUnplaced in index order. Renumbered so, neighbours sit near
  // each other in memory and a particle's candidates of one group come in ascending runs; the
  // groups keep the kinds apart (walls before fluid, as the scenes build them).
  static constexpr std::uint8_t kUnplaced = 255;
  static std::vector<std::int32_t> cell_order(std::span<const Vec3> pos, std::span<const std::uint8_t> group,
                                              double radius, const Domain& domain);
  // How far the particles are from that order: the share of particles that follow one of a later
  // group or cell (0 right after the renumbering; it grows as particles cross into other cells).
  static double disorder(std::span<const Vec3> pos, std::span<const std::uint8_t> group, double radius,
                         const Domain& domain);

 private:
  // The build's unit of work: T x T x T cells whose particles share one sorted candidate set.
  static constexpr int kTile = 2;
  struct Grid {
    static constexpr int reach = 2;  // cells of radius / reach, a (2 reach + 1)^3 stencil
    Vec3 lo;
    int dims[3];
    double cell[3];
    Grid(std::span<const Vec3> pos, std::span<const std::uint8_t> query, std::span<const std::uint8_t> target,
         double radius, const Domain& domain);
    long cells() const;  // throws when the particles spread over too many cells
    int coord(const Vec3& p, int k) const {
      const int c = static_cast<int>(std::floor((p[k] - lo[k]) / cell[k]));
      return std::clamp(c, 0, dims[k] - 1);
    }
    long id(const Vec3& p) const { return (long(coord(p, 2)) * dims[1] + coord(p, 1)) * dims[0] + coord(p, 0); }
  };
  static std::vector<long> order_keys(std::span<const Vec3> pos, std::span<const std::uint8_t> group, double radius,
                                      const Domain& domain, long& last);

  // cell list scratch
  std::vector<std::int32_t> cell_of_, cell_start_, sorted_;
  // The lists: particle i's list is count_[i] entries from start_[i] in the buffer of the thread
  // that built it, buf_[owner_[i]] (kept between builds: no allocation once they are large enough).
  std::vector<std::vector<std::int32_t>> buf_;
  std::vector<std::int64_t> count_, start_;
  std::vector<std::uint8_t> owner_;
  std::vector<std::vector<std::int32_t>> near_buf_;  // the near sub-lists, laid out as buf_; empty: none
  std::vector<std::int64_t> near_count_, near_start_;
  std::size_t pairs_ = 0;
  std::uint64_t generation_ = 0;
};

}  // namespace scc::mps
