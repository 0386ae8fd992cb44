// Particle storage and the field registry: every field follows append, erase and permute; ids
// stay with their particle; names resolve.
#include <doctest/doctest.h>

#include <set>
#include <string>

#include "scc/core/error.hpp"
#include "scc/sim/particles.hpp"

using namespace scc;

namespace {
// Fills every field of particle i with values derived from its id, so any field that does not
// follow a reordering is caught.
void stamp(Particles& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v = double(p.id[i]);
    p.visit([&](const FieldInfo& f, auto& a) {
      using T = typename std::decay_t<decltype(a)>::value_type;
      if (f.name == "id") return;
      if constexpr (std::is_same_v<T, Vec3>) a[i] = Vec3(v, 2 * v, 3 * v);
      else if constexpr (std::is_same_v<T, ParticleKind>) a[i] = static_cast<ParticleKind>(p.id[i] % 3);
      else a[i] = static_cast<T>(p.id[i] % 100);
    });
  }
}
bool stamped(const Particles& p) {
  bool ok = true;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v = double(p.id[i]);
    p.visit([&](const FieldInfo& f, const auto& a) {
      using T = typename std::decay_t<decltype(a)>::value_type;
      if (f.name == "id") return;
      if constexpr (std::is_same_v<T, Vec3>) ok = ok && a[i] == Vec3(v, 2 * v, 3 * v);
      else if constexpr (std::is_same_v<T, ParticleKind>) ok = ok && a[i] == static_cast<ParticleKind>(p.id[i] % 3);
      else ok = ok && a[i] == static_cast<T>(p.id[i] % 100);
    });
  }
  return ok;
}
}  // namespace

TEST_CASE("particles: append gives fresh ids and initial values to every field") {
  Particles p;
  CHECK(p.append(3) == 0);
  CHECK(p.append(2) == 3);
  CHECK(p.size() == 5);
  std::size_t sizes_ok = 0;
  p.visit([&](const FieldInfo&, const auto& a) { sizes_ok += a.size() == 5; });
  CHECK(sizes_ok == Particles::fields().size());
  for (std::size_t i = 0; i < 5; ++i) CHECK(p.id[i] == std::int64_t(i));
  CHECK(p.material[4] == -1);
  CHECK(p.active[4] == 1);
}

TEST_CASE("particles: permute and erase move every field with its particle") {
  Particles p;
  p.append(10);
  stamp(p);
  const std::int32_t order[10] = {9, 3, 0, 7, 1, 8, 2, 6, 4, 5};
  p.permute(order);
  CHECK(p.id[0] == 9);
  CHECK(p.id[1] == 3);
  CHECK(stamped(p));
  std::uint8_t remove[10] = {0, 1, 0, 0, 1, 0, 0, 0, 0, 1};
  const auto map = p.erase(remove);
  CHECK(p.size() == 7);
  CHECK(map[1] == -1);
  CHECK(map[2] == 1);
  CHECK(p.id[1] == 0);  // was at 2
  CHECK(stamped(p));
  // ids stay unique after removal and new particles continue the count
  p.append(2);
  std::set<std::int64_t> ids(p.id.begin(), p.id.end());
  CHECK(ids.size() == 9);
  CHECK(p.id.back() == 11);
  const std::int32_t bad[3] = {0, 1, 2};
  CHECK_THROWS_AS(p.permute(bad), ConfigError);
}

TEST_CASE("particles: registry names, roles and readers") {
  REQUIRE(Particles::find("pressure") != nullptr);
  CHECK(Particles::find("pressure")->unit == "Pa");
  CHECK(Particles::find("pressure")->role == FieldRole::state);
  CHECK(Particles::find("u_star")->role == FieldRole::scratch);
  CHECK(Particles::find("colour") == nullptr);
  std::set<std::string_view> names;
  for (const auto& f : Particles::fields()) {
    CHECK(!f.unit.empty());
    CHECK(!f.doc.empty());
    names.insert(f.name);
  }
  CHECK(names.size() == Particles::fields().size());  // no name twice

  Particles p;
  p.append(2);
  p.velocity[1] = Vec3(3, 4, 0);
  p.body[1] = 0;
  CHECK(FieldReader(p, "speed", "t")(1) == 5.0);
  CHECK(FieldReader(p, "vy", "t")(1) == 4.0);
  CHECK(FieldReader(p, "body", "t")(0) == 0.0);  // none
  CHECK(FieldReader(p, "body", "t")(1) == 1.0);  // 1-based
  CHECK(FieldReader(p, "body", "t").integer());
  CHECK_THROWS_WITH_AS(FieldReader(p, "u_star", "probe"), doctest::Contains("probe: expected one of pressure, kind, material, id"),
                       ConfigError);
}
