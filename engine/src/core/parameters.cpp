#include "scc/core/parameters.hpp"

#include <cmath>

#include "scc/core/error.hpp"

namespace scc {

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  const bool has_lo = lo > -std::numeric_limits<double>::infinity();
  const bool has_hi = hi < std::numeric_limits<double>::infinity();
  if (has_lo && has_hi)
    return std::string("in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + (hi_open ? ")" : "]");
  if (has_lo) return (lo_open ? "> " : ">= ") + format_number(lo);
  if (has_hi) return (hi_open ? "< " : "<= ") + format_number(hi);
  return "a finite number";
}

std::string_view type_name(ParamType t) {
  switch (t) {
    case ParamType::number: return "number";
    case ParamType::integer: return "integer";
    case ParamType::boolean: return "boolean";
    case ParamType::text: return "string";
    case ParamType::choice: return "choice";
    case ParamType::vector: return "vector";
  }
  return "?";
}

std::vector<std::string> split_list(std::string_view text, char separator) {
  std::vector<std::string> items;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t end = text.find(separator, start);
    if (end == std::string_view::npos) end = text.size();
    items.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  return items;
}

namespace {
// Calls f(choice) for every entry of "a|b|c".
template <class F>
void for_each_choice(std::string_view choices, F&& f) {
  for (std::size_t start = 0; start <= choices.size();) {
    std::size_t bar = choices.find('|', start);
    if (bar == std::string_view::npos) bar = choices.size();
    f(choices.substr(start, bar - start));
    start = bar + 1;
  }
}
// "one of "a", "b"" from "a|b" (the wording of the Lua helpers' get_string)
std::string choice_list(std::string_view choices) {
  std::string s = "one of ";
  bool first = true;
  for_each_choice(choices, [&](std::string_view c) {
    s.append(first ? "\"" : ", \"").append(c).append("\"");
    first = false;
  });
  return s;
}
}  // namespace

std::string ParamInfo::describe_allowed() const {
  if (type == ParamType::choice) return choice_list(allowed.choices);
  if (type == ParamType::vector) return "finite numbers";
  if ((type == ParamType::number || type == ParamType::integer) && allowed.range.bounded()) return allowed.range.describe();
  return "";
}

void check_number(const ParamInfo& p, double v) {
  if (!std::isfinite(v) || !p.allowed.range.contains(v))
    throw ConfigError(expected(std::string(p.key), p.allowed.range.describe(), v));
}

void check_text(const ParamInfo& p, const std::string& v) {
  if (p.allowed.choices.empty()) return;
  bool ok = false;
  for_each_choice(p.allowed.choices, [&](std::string_view c) { ok = ok || c == v; });
  if (!ok) throw ConfigError(std::string(p.key) + ": expected " + choice_list(p.allowed.choices) + ", got \"" + v + "\"");
}

void check_vector(const ParamInfo& p, const Vec3& v) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(v[k])) throw ConfigError(expected(std::string(p.key), "finite numbers", v[k]));
}

}  // namespace scc
