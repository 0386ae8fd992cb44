#pragma once
// Cell-list neighbour search into a compressed (CSR) neighbour list.
//
// Layout: offsets (n+1) and indices; pairs are stored for every "query" particle, pointing at any
// "target" particle within the radius (self excluded). Dummy boundary particles are targets but
// never queries, which saves their rows. Distances are not stored (the kernels recompute them from
// positions that move within a step; the list radius carries a skin for that). Rejected: storing
// r_ij (28 bytes per pair instead of 4: 700 MB at 200k particles and 125 neighbours).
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
             std::span<const std::uint8_t> second = {});

  std::span<const std::int32_t> of(std::size_t i) const {
    return {indices_.data() + offsets_[i], indices_.data() + offsets_[i + 1]};
  }
  std::size_t pairs() const { return indices_.size(); }
  // Drops every entry j with drop[j] != 0 from every list, keeping the order (one pass over the
  // pairs, no search): for particles that left the scene's active set since the build.
  void drop_targets(std::span<const std::uint8_t> drop);

 private:
  std::vector<std::int64_t> offsets_;
  std::vector<std::int32_t> indices_;
  // cell list scratch
  std::vector<std::int32_t> cell_of_, cell_start_, sorted_;
  std::vector<std::vector<std::int32_t>> buf_;  // per-thread lists during a build
  std::vector<std::int64_t> count_, start_;
};

}  // namespace scc::mps
