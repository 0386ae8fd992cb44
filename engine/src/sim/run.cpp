// The run loop: steps until a stop rule holds, writes frames on schedule, prints progress.
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <type_traits>

#include "scc/core/error.hpp"
#include "scc/io/run_writer.hpp"
#include "scene_impl.hpp"

namespace scc {
namespace {

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--:--";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

// Every field the registry marks for output (position, velocity, pressure and kind in their typed
// slots, the others as doubles with their FieldCode applied).
void write_frame(io::RunWriter& w, const Scene& scene, bool rheology) {
  const Particles& p = scene.particles();
  const std::size_t n = p.size();
  std::vector<std::int8_t> kind(n);
  for (std::size_t i = 0; i < n; ++i) kind[i] = static_cast<std::int8_t>(p.kind[i]);
  io::FrameView f;
  f.time = scene.time();
  f.step = scene.steps();
  f.position = p.position;
  f.velocity = p.velocity;
  f.pressure = p.pressure;
  f.kind = kind;
  std::vector<std::vector<double>> columns;
  columns.reserve(Particles::fields().size());
  p.visit([&](const FieldInfo& info, const auto& a) {
    using T = typename std::decay_t<decltype(a)>::value_type;
    if constexpr (!std::is_same_v<T, Vec3>) {
      if (info.name == "pressure" || info.name == "kind") return;
      if (info.output == FieldOutput::never) return;
      if (info.output == FieldOutput::rheology && !rheology) return;
      if (info.output == FieldOutput::bodies && scene.body_count() == 0) return;
      auto& c = columns.emplace_back(n);
      for (std::size_t i = 0; i < n; ++i) c[i] = encoded(info, p, i, a[i], true);
      f.extra.push_back({std::string(info.name), c});
    }
  });
  w.write_frame(f);
}

}  // namespace

SCC_PARAM_REGISTRY_DEFINE(RunDef, SCC_RUN_PARAMETERS)

RunReport Scene::run(const RunDef& d, const StepCallback& on_step) {
  check_parameters(d);  // SCC_RUN_PARAMETERS
  initialize();
  Impl& s = *impl_;
  const double wall0 = omp_get_wtime();
  RunReport rep;
  std::optional<io::RunWriter> writer;
  if (!d.output.empty()) {
    writer.emplace(d.output, d.case_name, s.def.dim, s.def.spacing);
    for (const auto& [k, v] : d.parameters) writer->set_parameter(k, v);
    writer->set_attribute("t_end", d.t_end);
    writer->set_attribute("stop", d.stop);
    writer->set_attribute("particles", double(s.p.size()));
    writer->set_attribute("fluid_particles", double(s.fluid_count));
    writer->set_attribute("status", "running");
    write_frame(*writer, *this, s.need_rheology);
  }
  double last_frame = s.clock.time;
  double next_frame = s.clock.time + d.output_every;
  // On a terminal the progress line is rewritten in place every progress_every seconds; into a file
  // or a pipe a line is written at most every 10 s of wall time (a long run's log stays readable).
  const bool tty = isatty(fileno(stderr)) != 0;
  const double progress_every = tty ? d.progress_every : std::max(d.progress_every, 10.0);
  double next_progress = wall0 + progress_every;
  const double t_start = s.clock.time;
  const long step0 = s.clock.steps;
  try {
    while (true) {
      if (s.clock.time >= d.t_end - 1e-12) { rep.stop_reason = "time"; break; }
      if (d.max_steps >= 0 && s.clock.steps - step0 >= d.max_steps) { rep.stop_reason = "steps"; break; }
      const StepReport st = step();
      rep.viscosity_iterations += st.viscosity_iterations;
      rep.pressure_iterations += st.pressure_iterations;
      rep.rejected += st.rejected;
      rep.neighbour_builds += st.neighbour_rebuild;
      rep.removed += st.removed;
      rep.t_neighbours += st.t_neighbours;
      rep.t_rheology += st.t_rheology;
      rep.t_viscosity += st.t_viscosity;
      rep.t_pressure += st.t_pressure;
      rep.t_other += st.t_other;
      const bool go_on = on_step ? on_step(st) : true;
      if (writer && s.clock.time >= next_frame - 1e-12) {
        write_frame(*writer, *this, s.need_rheology);
        last_frame = s.clock.time;
        while (next_frame <= s.clock.time + 1e-12) next_frame += d.output_every;
      }
      const double now = omp_get_wtime();
      if (d.progress && now >= next_progress) {
        const double done = (s.clock.time - t_start) / (d.t_end - t_start);
        const double left = done > 0 ? (now - wall0) * (1 - done) / done : NAN;
        char rej[48] = "";
        if (rep.rejected > 0) std::snprintf(rej, sizeof rej, "  rejected %ld", rep.rejected);
        std::fprintf(stderr, "%st = %.4f / %.4g s  step %ld  dt %.2e s  |u|max %.3g m/s  iter v/p %d/%d%s  wall %s  left %s%s%s",
                     tty ? "\r\033[K" : "", s.clock.time, d.t_end, s.clock.steps, st.dt, st.max_speed,
                     st.viscosity_iterations, st.pressure_iterations, rej, hms(now - wall0).c_str(), hms(left).c_str(),
                     d.stop == "rest" ? " (or at rest)" : "", tty ? "" : "\n");
        std::fflush(stderr);
        s.progress_line_open = tty;
        next_progress = now + progress_every;
      }
      if (!go_on) { rep.stop_reason = "callback"; break; }
      if (d.stop == "rest" && s.clock.time >= d.rest_min_time) {
        const double ke_per_mass = st.kinetic_energy / (double(s.fluid_count) * std::pow(s.def.spacing, s.def.dim) *
                                                        s.wall_density);
        if (ke_per_mass < d.rest_energy) { rep.stop_reason = "rest"; break; }
      }
    }
  } catch (const std::exception& e) {
    if (s.progress_line_open) std::fputc('\n', stderr);
    s.progress_line_open = false;
    if (writer) {
      writer->set_attribute("status", std::string("error: ") + e.what());
      writer->close(omp_get_wtime() - wall0);
    }
    throw;
  }
  rep.steps = s.clock.steps - step0;
  rep.time = s.clock.time;
  rep.wall_time = omp_get_wtime() - wall0;
  if (writer) {
    // The final state, unless it is the last frame already (a repeated time confuses readers).
    if (writer->frames() == 0 || s.clock.time > last_frame) write_frame(*writer, *this, s.need_rheology);
    writer->set_attribute("status", "finished: " + rep.stop_reason);
    writer->set_attribute("steps", double(rep.steps));
    writer->set_attribute("removed_particles", double(s.removed_count));
    writer->set_attribute("removed_volume_m3", s.removed_volume);
    writer->close(rep.wall_time);
    rep.frames = writer->frames();
    rep.output = writer->path();
  }
  if (s.progress_line_open) std::fputc('\n', stderr);
  s.progress_line_open = false;
  if (d.progress) {
    char removed[96] = "";
    if (rep.removed > 0) std::snprintf(removed, sizeof removed, ", %ld particles went over the top", rep.removed);
    std::fprintf(stderr, "done: t = %.4f s, %ld steps (%ld neighbour builds, %ld rejected%s), wall %s, stop: %s\n",
                 s.clock.time, rep.steps, rep.neighbour_builds, rep.rejected, removed, hms(rep.wall_time).c_str(),
                 rep.stop_reason.c_str());
  }
  return rep;
}

}  // namespace scc
