#include "scc/rheology/law.hpp"

#include <type_traits>

namespace scc::rheology {

Response evaluate(const Law& law, const PointState& s) {
  return std::visit([&](const auto& l) { return evaluate(l, s); }, law);
}

bool needs_shear_rate(const Law& law) { return !std::holds_alternative<Newtonian>(law); }

bool needs_normal_stress(const Law& law) {
  return std::holds_alternative<VgmSimplified>(law) || std::holds_alternative<Mortar>(law) ||
         std::holds_alternative<CaAssembly>(law);
}

bool accumulates_strain(const Law& law) { return std::holds_alternative<VgmSimplified>(law); }

void validate(const Law& law, const std::string& where) {
  std::visit([&](const auto& l) { validate(l, where); }, law);
}

std::string name(const Law& law) {
  return std::visit(
      [](const auto& l) -> std::string {
        using T = std::decay_t<decltype(l)>;
        if constexpr (std::is_same_v<T, Newtonian>) return "newtonian";
        else if constexpr (std::is_same_v<T, Bingham>) return "bingham";
        else if constexpr (std::is_same_v<T, VgmSimplified>) return "vgm";
        else if constexpr (std::is_same_v<T, Mortar>) return "mortar";
        else return "ca_assembly";
      },
      law);
}

}  // namespace scc::rheology
