// The field registry and the storage operations that every field follows.
#include "scc/sim/particles.hpp"

#include <array>
#include <type_traits>

#include "scc/core/error.hpp"

namespace scc {
namespace {
#define SCC_FIELD_INFO(type, name, init, unit, role, output, code, doc) \
  FieldInfo{#name, unit, FieldRole::role, FieldOutput::output, FieldCode::code, doc},
constexpr FieldInfo registry[] = {SCC_PARTICLE_FIELDS(SCC_FIELD_INFO)};
#undef SCC_FIELD_INFO
}  // namespace

std::span<const FieldInfo> Particles::fields() { return registry; }

const FieldInfo* Particles::find(std::string_view name) {
  for (const auto& f : registry)
    if (f.name == name) return &f;
  return nullptr;
}

void Particles::resize(std::size_t n) {
  const std::size_t old = size();
#define SCC_FIELD_RESIZE(type, name, init, unit, role, output, code, doc) name.resize(n, init);
  SCC_PARTICLE_FIELDS(SCC_FIELD_RESIZE)
#undef SCC_FIELD_RESIZE
  for (std::size_t i = old; i < n; ++i) id[i] = next_id++;
}

std::size_t Particles::append(std::size_t n) {
  const std::size_t first = size();
  resize(first + n);
  return first;
}

std::vector<std::int32_t> Particles::erase(std::span<const std::uint8_t> remove) {
  const std::size_t n = size();
  if (remove.size() != n) throw ConfigError("Particles::erase: mask length differs from the particle count");
  std::vector<std::int32_t> map(n, -1);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!remove[i]) map[i] = static_cast<std::int32_t>(k++);
  visit([&](const FieldInfo&, auto& a) {
    for (std::size_t i = 0; i < n; ++i)
      if (map[i] >= 0 && std::size_t(map[i]) != i) a[map[i]] = a[i];
    a.resize(k);
  });
  return map;
}

void Particles::permute(std::span<const std::int32_t> order) {
  const std::size_t n = size();
  if (order.size() != n) throw ConfigError("Particles::permute: order length differs from the particle count");
  visit([&](const FieldInfo&, auto& a) {
    auto b = a;  // one field at a time: peak memory is the largest field, not the whole store
    for (std::size_t k = 0; k < n; ++k) a[k] = b[order[k]];
  });
}

void Particles::copy_fields(const Particles& from, FieldRole role) {
#define SCC_FIELD_COPY(type, name, init, unit, r, output, code, doc) \
  if (FieldRole::r == role) name.assign(from.name.begin(), from.name.end());
  SCC_PARTICLE_FIELDS(SCC_FIELD_COPY)
#undef SCC_FIELD_COPY
}

FieldReader::FieldReader(const Particles& p, std::string_view name, std::string_view where) : p_(&p) {
  static constexpr const char* components[] = {"vx", "vy", "vz", "x", "y", "z"};
  for (int k = 0; k < 6; ++k)
    if (name == components[k]) {
      src_ = Source::component;
      axis_ = k % 3;
      data_ = k < 3 ? p.velocity.data() : p.position.data();
      return;
    }
  if (name == "speed") { src_ = Source::norm; data_ = p.velocity.data(); return; }
  if (name == "count") { src_ = Source::one; integer_ = true; return; }
  bool found = false;
  p.visit([&](const FieldInfo& f, const auto& a) {
    using T = typename std::decay_t<decltype(a)>::value_type;
    if (found || f.name != name || f.role == FieldRole::scratch) return;
    if constexpr (!std::is_same_v<T, Vec3>) {
      found = true;
      info_ = &f;
      data_ = a.data();
      integer_ = !std::is_floating_point_v<T>;
      if constexpr (std::is_same_v<T, double>) src_ = Source::f64;
      else if constexpr (std::is_same_v<T, std::int8_t>) src_ = Source::i8;
      else if constexpr (std::is_same_v<T, std::uint8_t>) src_ = Source::u8;
      else if constexpr (std::is_same_v<T, std::int32_t>) src_ = Source::i32;
      else if constexpr (std::is_same_v<T, std::int64_t>) src_ = Source::i64;
      else if constexpr (std::is_same_v<T, ParticleKind>) src_ = Source::kind;
      else static_assert(sizeof(T) == 0, "FieldReader: a field type without a Source");
    }
  });
  if (!found)
    throw ConfigError(std::string(where) + ": expected one of " + names() + ", got \"" + std::string(name) + "\"");
}

double FieldReader::operator()(std::size_t i) const {
  auto code = [&](auto v) { return encoded(*info_, *p_, i, v, false); };
  switch (src_) {
    case Source::f64: return static_cast<const double*>(data_)[i];
    case Source::i8: return code(static_cast<const std::int8_t*>(data_)[i]);
    case Source::u8: return code(static_cast<const std::uint8_t*>(data_)[i]);
    case Source::i32: return code(static_cast<const std::int32_t*>(data_)[i]);
    case Source::i64: return code(static_cast<const std::int64_t*>(data_)[i]);
    case Source::kind: return code(static_cast<const ParticleKind*>(data_)[i]);
    case Source::component: return static_cast<const Vec3*>(data_)[i][axis_];
    case Source::norm: return static_cast<const Vec3*>(data_)[i].norm();
    case Source::one: return 1.0;
  }
  return 0.0;
}

std::string FieldReader::names() {
  std::string s;
  Particles none;
  none.visit([&](const FieldInfo& f, const auto& a) {
    using T = typename std::decay_t<decltype(a)>::value_type;
    if (f.role != FieldRole::scratch && !std::is_same_v<T, Vec3>) s += std::string(f.name) + ", ";
  });
  return s + "vx, vy, vz, speed, x, y, z, count";
}

std::string FieldReader::vector_names() {
  std::string s;
  Particles none;
  none.visit([&](const FieldInfo& f, const auto& a) {
    using T = typename std::decay_t<decltype(a)>::value_type;
    if (f.role != FieldRole::scratch && std::is_same_v<T, Vec3>) s += (s.empty() ? "" : ", ") + std::string(f.name);
  });
  return s;
}

}  // namespace scc
