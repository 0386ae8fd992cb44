#pragma once
// Parameter descriptors: the one declaration of every parameter of a definition struct (SceneDef,
// RunDef). A struct lists its parameters in an X-macro, X(type, name, default, unit, allowed, doc),
// in the style of SCC_PARTICLE_FIELDS (particles.hpp). From that list come the struct's members and
// defaults (SCC_PARAM_MEMBER), the descriptor table (SCC_PARAM_INFO: key, type, unit, allowed
// values, doc), the checks made when the object is created (check_parameters), the Lua reader of
// the bindings and the tables of keys in docs/scripting.md (scc.parameters(), scripts/tools/).
// The key is the member's name, which is also the Lua name.
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "scc/core/types.hpp"

namespace scc {

// The items of a list written as text ("a,b", or one item per line), in order; an empty text gives
// none and a trailing separator adds no item.
std::vector<std::string> split_list(std::string_view text, char separator);

// Allowed values of a number: [lo, hi], each end open or closed. Messages take their text from it.
struct Range {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  static constexpr Range any() { return {}; }
  static constexpr Range positive() { return above(0); }                                      // "> 0"
  static constexpr Range at_least(double v) { return {v, std::numeric_limits<double>::infinity(), false, false}; }
  static constexpr Range above(double v) { return {v, std::numeric_limits<double>::infinity(), true, false}; }
  static constexpr Range closed(double a, double b) { return {a, b, false, false}; }       // "in [a, b]"
  static constexpr Range open(double a, double b) { return {a, b, true, true}; }          // "in (a, b)"
  static constexpr Range open_closed(double a, double b) { return {a, b, true, false}; }  // "in (a, b]"
  static constexpr Range closed_open(double a, double b) { return {a, b, false, true}; }  // "in [a, b)"
  bool contains(double v) const;  // false for NaN
  bool bounded() const { return lo > -std::numeric_limits<double>::infinity() || hi < std::numeric_limits<double>::infinity(); }
  std::string describe() const;   // "> 0", ">= 1", "in [0, 1]", "in (0, 1]"; "a finite number" for any()
};

// What a parameter holds; follows from its C++ type (std::string with choices is a choice).
enum class ParamType : std::uint8_t { number, integer, boolean, text, choice, vector };
std::string_view type_name(ParamType t);  // "number", "integer", "boolean", "string", "choice", "vector"

// The allowed values: a range for numbers, a list "a|b|c" for a choice; vectors must be finite.
struct Allowed {
  Range range;
  std::string_view choices;  // empty: any string
};
namespace allow {
constexpr Allowed any() { return {}; }
constexpr Allowed positive() { return {Range::positive(), {}}; }
constexpr Allowed at_least(double v) { return {Range::at_least(v), {}}; }
constexpr Allowed above(double v) { return {Range::above(v), {}}; }
constexpr Allowed closed(double a, double b) { return {Range::closed(a, b), {}}; }
constexpr Allowed open(double a, double b) { return {Range::open(a, b), {}}; }
constexpr Allowed open_closed(double a, double b) { return {Range::open_closed(a, b), {}}; }
constexpr Allowed closed_open(double a, double b) { return {Range::closed_open(a, b), {}}; }
constexpr Allowed one_of(std::string_view choices) { return {{}, choices}; }  // "cg|cholmod"
constexpr Allowed finite() { return {}; }  // vectors
}  // namespace allow

struct ParamInfo {
  std::string_view key;   // the member's name and the Lua key (a string literal: NUL-terminated)
  ParamType type;
  std::string_view unit;  // SI unit, "l0" for a length in particle spacings, "-" for none
  Allowed allowed;
  std::string_view doc;   // one line
  std::string describe_allowed() const;  // "in (0, 1]", "\"cg\" or \"cholmod\"" ...; "" if anything goes
};

// Another key for a parameter (kept for scripts written before the parameter was renamed).
struct ParamAlias {
  std::string_view alias, key;
};

template <class T>
constexpr ParamType param_type(bool has_choices) {
  if constexpr (std::is_same_v<T, bool>) return ParamType::boolean;
  else if constexpr (std::is_integral_v<T>) return ParamType::integer;
  else if constexpr (std::is_floating_point_v<T>) return ParamType::number;
  else if constexpr (std::is_same_v<T, Vec3>) return ParamType::vector;
  else return has_choices ? ParamType::choice : ParamType::text;
}

// Throw ConfigError "<key>: expected <allowed>, got <value>" (the format of scc::expected).
void check_number(const ParamInfo& p, double v);
void check_text(const ParamInfo& p, const std::string& v);
void check_vector(const ParamInfo& p, const Vec3& v);
template <class T>
void check_value(const ParamInfo& p, const T& v) {
  if constexpr (std::is_same_v<T, bool>) return;
  else if constexpr (std::is_arithmetic_v<T>) check_number(p, static_cast<double>(v));
  else if constexpr (std::is_same_v<T, Vec3>) check_vector(p, v);
  else check_text(p, v);
}
// Every registry parameter of a definition struct against its allowed values, in declaration order.
template <class Def>
void check_parameters(const Def& d) {
  Def::visit(d, [](const ParamInfo& p, const auto& v) { check_value(p, v); });
}

}  // namespace scc

// The pieces a definition struct builds from its X-macro list (see SceneDef in scene.hpp):
#define SCC_PARAM_MEMBER(type, name, init, unit, allowed, doc) type name = init;
#define SCC_PARAM_INFO(type, name, init, unit, allowed, doc) \
  ::scc::ParamInfo{#name, ::scc::param_type<type>(!::scc::allow::allowed.choices.empty()), unit, ::scc::allow::allowed, doc},
#define SCC_PARAM_VISIT(type, name, init, unit, allowed, doc) f(info[k++], d.name);
// Inside the struct: registry() (the descriptors in declaration order) and visit(d, f), which calls
// f(info, member) for every parameter of d (a Def or a const Def).
#define SCC_PARAM_REGISTRY(LIST)                    \
  static std::span<const ::scc::ParamInfo> registry(); \
  template <class Def, class F>                     \
  static void visit(Def& d, F&& f) {                \
    const auto info = registry();                   \
    std::size_t k = 0;                              \
    LIST(SCC_PARAM_VISIT)                           \
  }
// In one source file: the definition of Type::registry().
#define SCC_PARAM_REGISTRY_DEFINE(Type, LIST)                                    \
  std::span<const ::scc::ParamInfo> Type::registry() {                           \
    static constexpr ::scc::ParamInfo info[] = {LIST(SCC_PARAM_INFO)};           \
    return info;                                                                 \
  }
