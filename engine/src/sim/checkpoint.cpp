// Checkpoints: the State (sim/scene_impl.hpp) written to and read from one HDF5 file, so a run
// stopped at any step continues bit-identically (same thread count, the "cg" or "cholmod" solver;
// "amg" sets its hierarchy up anew, so it continues within the solver tolerance instead).
//
// Layout (format "sccflow-checkpoint" version 2; version 1, without the casting groups, is read too):
//   /meta        attributes format, version, dim, spacing, created; clock_time, clock_steps,
//                clock_dt_last, clock_dt_limit; fluid_count, removed_count, removed_volume,
//                lists_valid
//   /particles   one dataset per field of the registry that is not scratch (N or N x 3), and
//                x_list (positions of the last neighbour-list build: the lists are rebuilt from
//                them, so they hold the same pairs in the same order as in the run that wrote it)
//   /walls/NNNNN attributes name; datasets members, displacement, velocity
//   /bodies/NNNNN datasets members, local, mass, centre, orientation (w x y z), velocity, omega
//   /run         the run in progress (RunState: schedule, totals, probe rows, the case's
//                parameters as "name=value" lines)
//   /finished/NNNNN the reports of the runs that ended
//   /inlets/NNNNN, /outlets/NNNNN  attributes name and the totals (InletTotals, OutletTotals)
//   /sequence    attributes output, frames, last_frame, first_stage; /sequence/stages/NNNNN the
//                stages (name, t_start, t_end, first_frame, frames)
//   walls that were taken away between stages carry the attribute removed = 1 and no members
// The definition (materials, wall geometry and motion laws, restraints) is not in it: the case
// script builds the scene again, and read_checkpoint checks that it is the same scene.
#include <hdf5.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <type_traits>

#include "io/hdf5_handle.hpp"
#include "scc/core/error.hpp"
#include "scc/core/parameters.hpp"
#include "scene_impl.hpp"

namespace scc {
namespace {

namespace fs = std::filesystem;
using io::h5::Handle;
constexpr std::int64_t kVersion = 2;

std::string index_name(std::size_t k) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%05zu", k);
  return buf;
}

template <class T>
struct H5Types;
template <> struct H5Types<double> { static hid_t file() { return H5T_IEEE_F64LE; } static hid_t mem() { return H5T_NATIVE_DOUBLE; } };
template <> struct H5Types<std::int8_t> { static hid_t file() { return H5T_STD_I8LE; } static hid_t mem() { return H5T_NATIVE_INT8; } };
template <> struct H5Types<std::uint8_t> { static hid_t file() { return H5T_STD_U8LE; } static hid_t mem() { return H5T_NATIVE_UINT8; } };
template <> struct H5Types<std::int32_t> { static hid_t file() { return H5T_STD_I32LE; } static hid_t mem() { return H5T_NATIVE_INT32; } };
template <> struct H5Types<std::int64_t> { static hid_t file() { return H5T_STD_I64LE; } static hid_t mem() { return H5T_NATIVE_INT64; } };
template <> struct H5Types<ParticleKind> : H5Types<std::int8_t> {};

// A vector of scalars or of Vec3 (N x 3) as one dataset.
template <class T>
void put(hid_t g, const std::string& name, const std::vector<T>& a, const std::string& path) {
  if constexpr (std::is_same_v<T, Vec3>) {
    const hsize_t dims[2] = {a.size(), 3};
    io::h5::write_dataset(g, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, a.empty() ? nullptr : a.data()->data(), path);
  } else {
    const hsize_t dims[1] = {a.size()};
    io::h5::write_dataset(g, name, H5Types<T>::file(), H5Types<T>::mem(), dims, a.data(), path);
  }
}

template <class T>
void get(hid_t g, const std::string& name, std::vector<T>& a, std::size_t n, const std::string& path) {
  a.resize(n);
  if constexpr (std::is_same_v<T, Vec3>) {
    io::h5::read_dataset(g, name, H5T_NATIVE_DOUBLE, 3 * n, n ? a.data()->data() : nullptr, path);
  } else {
    io::h5::read_dataset(g, name, H5Types<T>::mem(), n, a.data(), path);
  }
}

void put_vec(hid_t g, const std::string& name, const Vec3& v, const std::string& path) { put(g, name, std::vector<Vec3>{v}, path); }
Vec3 get_vec(hid_t g, const std::string& name, const std::string& path) {
  std::vector<Vec3> v;
  get(g, name, v, 1, path);
  return v[0];
}

void put_rows(hid_t g, const std::string& name, const std::vector<std::vector<double>>& rows, std::size_t cols,
              const std::string& path) {
  std::vector<double> flat;
  for (const auto& r : rows) flat.insert(flat.end(), r.begin(), r.end());
  const hsize_t dims[2] = {rows.size(), cols};
  io::h5::write_dataset(g, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, flat.data(), path);
}

std::vector<std::vector<double>> get_rows(hid_t g, const std::string& name, const std::string& path) {
  const auto dims = io::h5::dataset_dims(g, name, path);
  if (dims.size() != 2) throw IoError("checkpoint: " + name + " is not a table", path);
  std::vector<double> flat(dims[0] * dims[1]);
  io::h5::read_dataset(g, name, H5T_NATIVE_DOUBLE, flat.size(), flat.data(), path);
  std::vector<std::vector<double>> rows(dims[0]);
  for (std::size_t r = 0; r < dims[0]; ++r) rows[r].assign(flat.begin() + r * dims[1], flat.begin() + (r + 1) * dims[1]);
  return rows;
}

// The numbers of a RunReport, each once.
#define SCC_RUN_REPORT_NUMBERS(X)                                                                          \
  X(steps) X(time) X(wall_time) X(frames) X(viscosity_iterations) X(pressure_iterations) X(rejected)      \
  X(neighbour_builds) X(removed) X(t_neighbours) X(t_rheology) X(t_viscosity) X(t_pressure) X(t_other)   \
  X(checkpoints) X(steady_since)
// Added with version 2 (absent in version 1: 0).
#define SCC_RUN_REPORT_NUMBERS_V2(X) X(poured) X(drained)

bool has_attribute(hid_t obj, const char* name) { return H5Aexists(obj, name) > 0; }

void put_report(hid_t g, const RunReport& r, const std::string& path) {
#define SCC_PUT(f) io::h5::write_attribute(g, #f, static_cast<double>(r.f), path);
  SCC_RUN_REPORT_NUMBERS(SCC_PUT)
  SCC_RUN_REPORT_NUMBERS_V2(SCC_PUT)
#undef SCC_PUT
  io::h5::write_attribute(g, "stage", r.stage, path);
  io::h5::write_attribute(g, "stop_reason", r.stop_reason, path);
  io::h5::write_attribute(g, "output", r.output, path);
  io::h5::write_attribute(g, "probes_csv", r.probes_csv, path);
  std::string cols;
  for (const auto& c : r.probe_columns) cols += (cols.empty() ? "" : "\n") + c;
  io::h5::write_attribute(g, "probe_columns", cols, path);
  put_rows(g, "probe_rows", r.probe_rows, r.probe_columns.size(), path);
}

void get_report(hid_t g, RunReport& r, const std::string& path) {
#define SCC_GET(f) r.f = static_cast<decltype(r.f)>(io::h5::read_double_attribute(g, #f, path));
  SCC_RUN_REPORT_NUMBERS(SCC_GET)
#undef SCC_GET
#define SCC_GET(f) \
  r.f = has_attribute(g, #f) ? static_cast<decltype(r.f)>(io::h5::read_double_attribute(g, #f, path)) : decltype(r.f){};
  SCC_RUN_REPORT_NUMBERS_V2(SCC_GET)
#undef SCC_GET
  if (has_attribute(g, "stage")) r.stage = io::h5::read_string_attribute(g, "stage", path);
  r.stop_reason = io::h5::read_string_attribute(g, "stop_reason", path);
  r.output = io::h5::read_string_attribute(g, "output", path);
  r.probes_csv = io::h5::read_string_attribute(g, "probes_csv", path);
  r.probe_columns = split_list(io::h5::read_string_attribute(g, "probe_columns", path), '\n');
  r.probe_rows = get_rows(g, "probe_rows", path);
}

}  // namespace

void Scene::write_checkpoint(const std::string& path) const { impl_->write_checkpoint(path); }

void Scene::Impl::write_checkpoint(const std::string& path) const {
  io::h5::silence_error_printing();
  const fs::path final_path(path);
  if (final_path.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(final_path.parent_path(), ec);
    if (ec) throw IoError("checkpoint: cannot create directory " + final_path.parent_path().string(), path);
  }
  // Written beside the target and renamed over it: a kill leaves the old checkpoint or the new one.
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  try {
    Handle fapl(io::h5::check_id(H5Pcreate(H5P_FILE_ACCESS), "cannot create property list", tmp), H5Pclose);
    io::h5::check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "cannot set format", tmp);
    Handle file(io::h5::check_id(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "cannot create file", tmp),
                H5Fclose);
    {
      Handle meta = io::h5::create_group(file.get(), "meta", tmp);
      const hid_t m = meta.get();
      io::h5::write_attribute(m, "format", std::string("sccflow-checkpoint"), tmp);
      io::h5::write_attribute(m, "version", kVersion, tmp);
      io::h5::write_attribute(m, "dim", std::int64_t{def.dim}, tmp);
      io::h5::write_attribute(m, "spacing", def.spacing, tmp);
      io::h5::write_attribute(m, "clock_time", clock.time, tmp);
      io::h5::write_attribute(m, "clock_steps", std::int64_t{clock.steps}, tmp);
      io::h5::write_attribute(m, "clock_dt_last", clock.dt_last, tmp);
      io::h5::write_attribute(m, "clock_dt_limit", clock.dt_limit, tmp);
      io::h5::write_attribute(m, "fluid_count", std::int64_t{fluid_count}, tmp);
      io::h5::write_attribute(m, "removed_count", std::int64_t{removed_count}, tmp);
      io::h5::write_attribute(m, "removed_volume", removed_volume, tmp);
      io::h5::write_attribute(m, "lists_valid", std::int64_t{lists_valid}, tmp);
      io::h5::write_attribute(m, "particles", std::int64_t(p.size()), tmp);
      io::h5::write_attribute(m, "next_id", std::int64_t{p.next_id}, tmp);
    }
    {
      Handle g = io::h5::create_group(file.get(), "particles", tmp);
      p.visit([&](const FieldInfo& f, const auto& a) {
        if (f.role != FieldRole::scratch) put(g.get(), std::string(f.name), a, tmp);
      });
      if (lists_valid) put(g.get(), "x_list", p.x_list, tmp);
    }
    {
      Handle g = io::h5::create_group(file.get(), "walls", tmp);
      for (std::size_t k = 0; k < walls.size(); ++k) {
        Handle w = io::h5::create_group(g.get(), index_name(k), tmp);
        io::h5::write_attribute(w.get(), "name", walls[k].def.name, tmp);
        io::h5::write_attribute(w.get(), "removed", std::int64_t{walls[k].removed}, tmp);
        put(w.get(), "members", walls[k].members, tmp);
        put_vec(w.get(), "displacement", walls[k].displacement, tmp);
        put_vec(w.get(), "velocity", walls[k].velocity, tmp);
      }
    }
    {
      Handle g = io::h5::create_group(file.get(), "bodies", tmp);
      for (std::size_t k = 0; k < bodies.size(); ++k) {
        const RigidBody& b = bodies[k];
        Handle h = io::h5::create_group(g.get(), index_name(k), tmp);
        put(h.get(), "members", b.members, tmp);
        put(h.get(), "local", b.local, tmp);
        put(h.get(), "mass", b.mass, tmp);
        put_vec(h.get(), "centre", b.centre, tmp);
        put(h.get(), "orientation", std::vector<double>{b.orientation.w(), b.orientation.x(), b.orientation.y(), b.orientation.z()}, tmp);
        put_vec(h.get(), "velocity", b.velocity, tmp);
        put_vec(h.get(), "omega", b.omega, tmp);
      }
    }
    {
      Handle g = io::h5::create_group(file.get(), "run", tmp);
      const hid_t r = g.get();
      io::h5::write_attribute(r, "begun", std::int64_t{run.begun}, tmp);
      io::h5::write_attribute(r, "in_progress", std::int64_t{run.in_progress}, tmp);
      io::h5::write_attribute(r, "t_start", run.t_start, tmp);
      io::h5::write_attribute(r, "step0", std::int64_t{run.step0}, tmp);
      io::h5::write_attribute(r, "next_frame", run.next_frame, tmp);
      io::h5::write_attribute(r, "last_frame", run.last_frame, tmp);
      io::h5::write_attribute(r, "frames_written", std::int64_t{run.frames}, tmp);
      io::h5::write_attribute(r, "next_probe", run.next_probe, tmp);
      io::h5::write_attribute(r, "last_probe", run.last_probe, tmp);
      io::h5::write_attribute(r, "next_checkpoint", run.next_checkpoint, tmp);
      io::h5::write_attribute(r, "wall_before", run.wall_before, tmp);
      io::h5::write_attribute(r, "still_anchor", run.still_anchor, tmp);
      std::string params;
      for (const auto& [k, v] : run.parameters) params += k + "=" + v + "\n";
      io::h5::write_attribute(r, "parameters", params, tmp);
      Handle t = io::h5::create_group(r, "totals", tmp);
      RunReport totals = run.totals;
      totals.probe_rows = run.probe_rows;
      put_report(t.get(), totals, tmp);
    }
    {
      Handle g = io::h5::create_group(file.get(), "finished", tmp);
      for (std::size_t k = 0; k < finished.size(); ++k) {
        Handle f = io::h5::create_group(g.get(), index_name(k), tmp);
        put_report(f.get(), finished[k], tmp);
      }
    }
    {
      Handle g = io::h5::create_group(file.get(), "inlets", tmp);
      for (std::size_t k = 0; k < inlets.size(); ++k) {
        Handle h = io::h5::create_group(g.get(), index_name(k), tmp);
        const InletTotals& t = inlets[k].totals;
        io::h5::write_attribute(h.get(), "name", inlets[k].name, tmp);
        io::h5::write_attribute(h.get(), "poured", t.poured, tmp);
        io::h5::write_attribute(h.get(), "particles", std::int64_t{t.particles}, tmp);
        io::h5::write_attribute(h.get(), "owed", t.owed, tmp);
        io::h5::write_attribute(h.get(), "asked", t.asked, tmp);
        io::h5::write_attribute(h.get(), "t_first", t.t_first, tmp);
        io::h5::write_attribute(h.get(), "t_last", t.t_last, tmp);
        io::h5::write_attribute(h.get(), "blocked", t.blocked, tmp);
        io::h5::write_attribute(h.get(), "owed_max", t.owed_max, tmp);
      }
    }
    {
      Handle g = io::h5::create_group(file.get(), "outlets", tmp);
      for (std::size_t k = 0; k < outlets.size(); ++k) {
        Handle h = io::h5::create_group(g.get(), index_name(k), tmp);
        io::h5::write_attribute(h.get(), "name", outlets[k].name, tmp);
        io::h5::write_attribute(h.get(), "volume", outlets[k].totals.volume, tmp);
        io::h5::write_attribute(h.get(), "particles", std::int64_t{outlets[k].totals.particles}, tmp);
      }
    }
    {
      Handle g = io::h5::create_group(file.get(), "sequence", tmp);
      io::h5::write_attribute(g.get(), "output", sequence.output, tmp);
      io::h5::write_attribute(g.get(), "frames", std::int64_t{sequence.frames}, tmp);
      io::h5::write_attribute(g.get(), "last_frame", sequence.last_frame, tmp);
      io::h5::write_attribute(g.get(), "first_stage", std::int64_t{sequence.first_stage}, tmp);
      Handle sg = io::h5::create_group(g.get(), "stages", tmp);
      for (std::size_t k = 0; k < sequence.stages.size(); ++k) {
        const io::StageRecord& r = sequence.stages[k];
        Handle h = io::h5::create_group(sg.get(), index_name(k), tmp);
        io::h5::write_attribute(h.get(), "name", r.name, tmp);
        io::h5::write_attribute(h.get(), "t_start", r.t_start, tmp);
        io::h5::write_attribute(h.get(), "t_end", r.t_end, tmp);
        io::h5::write_attribute(h.get(), "first_frame", std::int64_t{r.first_frame}, tmp);
        io::h5::write_attribute(h.get(), "frames", std::int64_t{r.frames}, tmp);
      }
    }
    io::h5::check(file.reset(), "cannot close file", tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw IoError("checkpoint: cannot rename " + tmp + " (" + ec.message() + ")", path);
}

void Scene::Impl::read_checkpoint(const std::string& path) {
  io::h5::silence_error_printing();
  if (!fs::exists(path)) throw IoError("restart: no checkpoint file", path);
  Handle file(io::h5::check_id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "cannot open checkpoint", path), H5Fclose);
  auto mismatch = [&](const std::string& what) {
    throw ConfigError("restart: the checkpoint " + path + " is not of this scene (" + what + ")");
  };
  Handle meta = io::h5::open_group(file.get(), "meta", path);
  const hid_t m = meta.get();
  if (!io::h5::has_link(file.get(), "particles") || io::h5::read_string_attribute(m, "format", path) != "sccflow-checkpoint")
    throw IoError("restart: not an sccflow checkpoint", path);
  const std::int64_t version = io::h5::read_int_attribute(m, "version", path);
  if (version != kVersion && version != 1)
    throw IoError("restart: checkpoint format version " + std::to_string(io::h5::read_int_attribute(m, "version", path)) +
                      ", this sccflow reads version " + std::to_string(kVersion),
                  path);
  if (io::h5::read_int_attribute(m, "dim", path) != def.dim) mismatch("dim");
  if (io::h5::read_double_attribute(m, "spacing", path) != def.spacing) mismatch("spacing");
  const auto n = static_cast<std::size_t>(io::h5::read_int_attribute(m, "particles", path));

  // The particles: the checkpoint's must be the scene's (by id), less those removed since.
  Particles q;
  bool missing_velocity_old = false;
  Handle pg = io::h5::open_group(file.get(), "particles", path);
  q.visit([&](const FieldInfo& f, auto& a) {
    if (f.role == FieldRole::scratch) return;
    // Fields added after version 2 was fixed (yield_projection's): absent from older files, they
    // start from their initial values.
    if ((f.name == "predictor_shear_rate" || f.name == "plug" || f.name == "rest_anchor" ||
         f.name == "yield_multiplier_d" || f.name == "yield_multiplier_s") &&
        !io::h5::has_link(pg.get(), std::string(f.name))) {
      using T = typename std::decay_t<decltype(a)>::value_type;
      a.assign(n, f.name == "plug" ? T(-1) : T(0));
      return;
    }
    // velocity_old (viscosity_rate = extrapolated), absent from older files: filled with the
    // velocity below (no extrapolation in the first step after the restart).
    if (f.name == "velocity_old" && !io::h5::has_link(pg.get(), std::string(f.name))) {
      missing_velocity_old = true;
      return;
    }
    get(pg.get(), std::string(f.name), a, n, path);
  });
  const bool valid = io::h5::read_int_attribute(m, "lists_valid", path) != 0;
  if (missing_velocity_old) q.velocity_old = q.velocity;
  if (valid) get(pg.get(), "x_list", q.x_list, n, path);
  else q.x_list.assign(n, Vec3::Zero());
  q.u_star.assign(n, Vec3::Zero());
  q.r_star.assign(n, Vec3::Zero());
  // Particles added while the scene ran (ids from the scene's set-up on) need only a material.
  q.next_id = io::h5::read_int_attribute(m, "next_id", path);
  {
    // By id, in any order (reorder_threshold renumbers the particles; a particle keeps its id).
    std::vector<std::int64_t> where(static_cast<std::size_t>(std::max<std::int64_t>(p.next_id, 0)), -1);
    for (std::size_t j = 0; j < p.size(); ++j)
      if (p.id[j] >= 0 && p.id[j] < p.next_id) where[static_cast<std::size_t>(p.id[j])] = static_cast<std::int64_t>(j);
    for (std::size_t i = 0; i < n; ++i) {
      if (q.id[i] >= p.next_id) {
        if (q.kind[i] != ParticleKind::fluid || q.material[i] < 0 || q.material[i] >= static_cast<int>(materials.size()))
          mismatch("particle id " + std::to_string(q.id[i]) + " added during the run has no material of this scene");
        continue;
      }
      const std::int64_t j = q.id[i] >= 0 ? where[static_cast<std::size_t>(q.id[i])] : -1;
      if (j < 0) mismatch("particle id " + std::to_string(q.id[i]) + " is not in the scene, or twice in the checkpoint");
      where[static_cast<std::size_t>(q.id[i])] = -1;
      if (p.kind[j] != q.kind[i] || p.material[j] != q.material[i] || p.wall[j] != q.wall[i] || p.body[j] != q.body[i])
        mismatch("particle id " + std::to_string(q.id[i]) + " differs in kind, material, wall or body");
    }
  }
  // Walls and bodies.
  Handle wg = io::h5::open_group(file.get(), "walls", path);
  if (io::h5::link_names(wg.get(), path).size() != walls.size()) mismatch("number of walls");
  for (std::size_t k = 0; k < walls.size(); ++k) {
    Handle w = io::h5::open_group(wg.get(), index_name(k), path);
    if (io::h5::read_string_attribute(w.get(), "name", path) != walls[k].def.name) mismatch("wall " + walls[k].def.name);
    const auto count = io::h5::dataset_dims(w.get(), "members", path).at(0);
    // A wall taken away since (remove_wall between stages) has no members in the checkpoint.
    const bool removed = has_attribute(w.get(), "removed") && io::h5::read_int_attribute(w.get(), "removed", path) != 0;
    if (removed && count != 0) mismatch("wall " + walls[k].def.name + " removed but with members");
    if (!removed && count != walls[k].members.size()) mismatch("members of wall " + walls[k].def.name);
    if (walls[k].removed && !removed) mismatch("wall " + walls[k].def.name + " was removed before the checkpoint's run");
    get(w.get(), "members", walls[k].members, count, path);
    if (removed) {
      walls[k].removed = true;
      walls[k].initial.clear();
    }
    walls[k].displacement = get_vec(w.get(), "displacement", path);
    walls[k].velocity = get_vec(w.get(), "velocity", path);
  }
  Handle bg = io::h5::open_group(file.get(), "bodies", path);
  if (io::h5::link_names(bg.get(), path).size() != bodies.size()) mismatch("number of bodies");
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    RigidBody& b = bodies[k];
    Handle h = io::h5::open_group(bg.get(), index_name(k), path);
    const auto count = io::h5::dataset_dims(h.get(), "members", path).at(0);
    if (count != b.members.size()) mismatch("members of body " + std::to_string(k + 1));
    get(h.get(), "members", b.members, count, path);
    get(h.get(), "local", b.local, count, path);
    get(h.get(), "mass", b.mass, count, path);
    b.centre = get_vec(h.get(), "centre", path);
    std::vector<double> q4;
    get(h.get(), "orientation", q4, 4, path);
    b.orientation = Eigen::Quaterniond(q4[0], q4[1], q4[2], q4[3]);
    b.velocity = get_vec(h.get(), "velocity", path);
    b.omega = get_vec(h.get(), "omega", path);
  }
  // The clock, the counters, the run.
  clock.time = io::h5::read_double_attribute(m, "clock_time", path);
  clock.steps = io::h5::read_int_attribute(m, "clock_steps", path);
  clock.dt_last = io::h5::read_double_attribute(m, "clock_dt_last", path);
  clock.dt_limit = io::h5::read_double_attribute(m, "clock_dt_limit", path);
  fluid_count = io::h5::read_int_attribute(m, "fluid_count", path);
  removed_count = io::h5::read_int_attribute(m, "removed_count", path);
  removed_volume = io::h5::read_double_attribute(m, "removed_volume", path);
  Handle rg = io::h5::open_group(file.get(), "run", path);
  const hid_t r = rg.get();
  run = RunState{};
  run.begun = static_cast<int>(io::h5::read_int_attribute(r, "begun", path));
  run.in_progress = io::h5::read_int_attribute(r, "in_progress", path) != 0;
  run.t_start = io::h5::read_double_attribute(r, "t_start", path);
  run.step0 = io::h5::read_int_attribute(r, "step0", path);
  run.next_frame = io::h5::read_double_attribute(r, "next_frame", path);
  run.last_frame = io::h5::read_double_attribute(r, "last_frame", path);
  run.frames = static_cast<int>(io::h5::read_int_attribute(r, "frames_written", path));
  run.next_probe = io::h5::read_double_attribute(r, "next_probe", path);
  run.last_probe = io::h5::read_double_attribute(r, "last_probe", path);
  run.next_checkpoint = io::h5::read_double_attribute(r, "next_checkpoint", path);
  run.wall_before = io::h5::read_double_attribute(r, "wall_before", path);
  // stop = "still" (added after version 2): absent, no rest window is in progress.
  run.still_anchor = io::h5::has_attribute(r, "still_anchor") ? io::h5::read_double_attribute(r, "still_anchor", path)
                                                               : std::numeric_limits<double>::quiet_NaN();
  {
    for (const std::string& kv : split_list(io::h5::read_string_attribute(r, "parameters", path), '\n')) {
      const std::size_t eq = kv.find('=');
      if (eq != std::string::npos) run.parameters.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
  }
  {
    Handle t = io::h5::open_group(r, "totals", path);
    get_report(t.get(), run.totals, path);
    run.probe_rows = std::move(run.totals.probe_rows);
    run.totals.probe_rows.clear();
  }
  Handle fg = io::h5::open_group(file.get(), "finished", path);
  finished.assign(io::h5::link_names(fg.get(), path).size(), RunReport{});
  for (std::size_t k = 0; k < finished.size(); ++k) {
    Handle f = io::h5::open_group(fg.get(), index_name(k), path);
    get_report(f.get(), finished[k], path);
  }

  // Casting (version 2): inlet and outlet totals, the sequence.
  inlets.clear();
  outlets.clear();
  sequence = Sequence{};
  if (io::h5::has_link(file.get(), "inlets")) {
    Handle g = io::h5::open_group(file.get(), "inlets", path);
    for (const auto& name : io::h5::link_names(g.get(), path)) {
      Handle h = io::h5::open_group(g.get(), name, path);
      InletState st;
      st.name = io::h5::read_string_attribute(h.get(), "name", path);
      st.totals.poured = io::h5::read_double_attribute(h.get(), "poured", path);
      st.totals.particles = io::h5::read_int_attribute(h.get(), "particles", path);
      st.totals.owed = io::h5::read_double_attribute(h.get(), "owed", path);
      st.totals.asked = io::h5::read_double_attribute(h.get(), "asked", path);
      st.totals.t_first = io::h5::read_double_attribute(h.get(), "t_first", path);
      st.totals.t_last = io::h5::read_double_attribute(h.get(), "t_last", path);
      // Checkpoints written before the blocked time was counted have neither: 0.
      if (io::h5::has_attribute(h.get(), "blocked")) st.totals.blocked = io::h5::read_double_attribute(h.get(), "blocked", path);
      if (io::h5::has_attribute(h.get(), "owed_max")) st.totals.owed_max = io::h5::read_double_attribute(h.get(), "owed_max", path);
      inlets.push_back(std::move(st));
    }
  }
  if (io::h5::has_link(file.get(), "outlets")) {
    Handle g = io::h5::open_group(file.get(), "outlets", path);
    for (const auto& name : io::h5::link_names(g.get(), path)) {
      Handle h = io::h5::open_group(g.get(), name, path);
      OutletState st;
      st.name = io::h5::read_string_attribute(h.get(), "name", path);
      st.totals.volume = io::h5::read_double_attribute(h.get(), "volume", path);
      st.totals.particles = io::h5::read_int_attribute(h.get(), "particles", path);
      outlets.push_back(std::move(st));
    }
  }
  if (io::h5::has_link(file.get(), "sequence")) {
    Handle g = io::h5::open_group(file.get(), "sequence", path);
    sequence.output = io::h5::read_string_attribute(g.get(), "output", path);
    sequence.frames = static_cast<int>(io::h5::read_int_attribute(g.get(), "frames", path));
    sequence.last_frame = io::h5::read_double_attribute(g.get(), "last_frame", path);
    sequence.first_stage = static_cast<int>(io::h5::read_int_attribute(g.get(), "first_stage", path));
    Handle sg = io::h5::open_group(g.get(), "stages", path);
    for (const auto& name : io::h5::link_names(sg.get(), path)) {
      Handle h = io::h5::open_group(sg.get(), name, path);
      io::StageRecord r;
      r.name = io::h5::read_string_attribute(h.get(), "name", path);
      r.t_start = io::h5::read_double_attribute(h.get(), "t_start", path);
      r.t_end = io::h5::read_double_attribute(h.get(), "t_end", path);
      r.first_frame = static_cast<int>(io::h5::read_int_attribute(h.get(), "first_frame", path));
      r.frames = static_cast<int>(io::h5::read_int_attribute(h.get(), "frames", path));
      sequence.stages.push_back(std::move(r));
    }
  }

  // Commit: the particles replace the scene's; the lists are rebuilt from x_list before the next
  // step (the same pairs in the same order as the run that wrote the checkpoint had).
  p = std::move(q);
  lists_valid = false;
  lists_hidden = false;
  if (valid) build_lists(p.x_list);
  for (const auto& w : walls)
    if (w.removed) {
      compute_bounds();  // without the walls taken away before the checkpoint
      break;
    }
  restored = true;
}

}  // namespace scc
