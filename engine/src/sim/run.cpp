// The run loop: steps until a stop rule holds, writes frames on schedule, prints progress.
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <type_traits>

#include "scc/core/error.hpp"
#include "scc/io/run_writer.hpp"
#include "scc/rheology/state.hpp"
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

// stop = "steady": the least-squares rate of each watched probe column over the rows of the last
// `window` seconds (from the last row at or before t - window, rows before `after` left out; NaN
// counts as 0, as a height where no concrete is). True when the window is full and every |rate|
// < `rate`; `since` is then the time of the window's first row.
bool steady(const std::vector<std::vector<double>>& rows, const std::vector<int>& cols, const RunDef& d,
            double& since, std::vector<double>& rates) {
  if (rows.empty()) return false;
  const double t = rows.back()[0];
  const double start = t - d.steady_window + 1e-9;
  std::size_t first = rows.size();
  for (std::size_t k = rows.size(); k-- > 0;) {
    if (rows[k][0] < d.steady_after - 1e-12) break;
    if (rows[k][0] <= start) { first = k; break; }
  }
  if (first == rows.size()) return false;  // the window is not full yet
  const double n = double(rows.size() - first);
  double tm = 0;
  for (std::size_t k = first; k < rows.size(); ++k) tm += rows[k][0] / n;
  double stt = 0;
  for (std::size_t k = first; k < rows.size(); ++k) stt += (rows[k][0] - tm) * (rows[k][0] - tm);
  rates.assign(cols.size(), 0.0);
  double worst = 0;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    auto value = [&](std::size_t k) { const double v = rows[k][cols[c]]; return std::isnan(v) ? 0.0 : v; };
    double vm = 0, stv = 0;
    for (std::size_t k = first; k < rows.size(); ++k) vm += value(k) / n;
    for (std::size_t k = first; k < rows.size(); ++k) stv += (rows[k][0] - tm) * (value(k) - vm);
    rates[c] = stv / stt;
    worst = std::max(worst, std::abs(rates[c]));
  }
  since = rows[first][0];
  return worst < d.steady_rate;
}

}  // namespace

SCC_PARAM_REGISTRY_DEFINE(RunDef, SCC_RUN_PARAMETERS)

// The run loop. Its schedule and totals live in the state (RunState), so a run continued from a
// checkpoint (RunDef::restart) writes the same frames, probe rows and checkpoints as the run that
// was never stopped. Per step: step -> totals -> probes -> on_step -> frame -> checkpoint ->
// progress -> stop rules.
RunReport Scene::run(const RunDef& d, const StepCallback& on_step, const ProbeSpec* probes) {
  check_parameters(d);  // SCC_RUN_PARAMETERS
  if (probes && !(probes->every > 0)) throw ConfigError(expected("probes.every", "> 0", probes ? probes->every : 0));
  // stop = "steady" watches probe columns (indices into a probe row, t being 0).
  std::vector<int> steady_cols;
  if (d.stop == "steady") {
    if (!probes) throw ConfigError("run: stop = \"steady\" watches the probes: give a probe series");
    std::vector<std::string> names;
    for (std::string name : split_list(d.steady_columns, ',')) {
      name.erase(0, name.find_first_not_of(' '));
      name.erase(name.find_last_not_of(' ') + 1);
      if (!name.empty()) names.push_back(name);
    }
    if (names.empty()) names = probes->columns;
    for (const auto& name : names) {
      const auto it = std::find(probes->columns.begin(), probes->columns.end(), name);
      if (it == probes->columns.end()) {
        std::string all;
        for (const auto& c : probes->columns) all += (all.empty() ? "" : ", ") + c;
        throw ConfigError("run.steady_columns: expected probe columns (" + all + "), got \"" + name + "\"");
      }
      steady_cols.push_back(static_cast<int>(it - probes->columns.begin()) + 1);
    }
  }
  initialize();
  Impl& s = *impl_;
  const int call = s.run_calls++;
  if (!d.restart.empty() && call == 0 && !s.restored) s.read_checkpoint(d.restart);
  // A restarted script passes again through the runs that had ended: they return their reports.
  if (s.restored && call < static_cast<int>(s.finished.size())) {
    RunReport done = s.finished[call];
    done.restarted = true;
    return done;
  }
  const bool resume = s.restored && s.run.in_progress && call == s.run.begun - 1;
  if (s.restored && !resume && call != s.run.begun)
    throw ConfigError("restart: the script's scene:run calls do not match the checkpoint's (call " +
                      std::to_string(call + 1) + ", the checkpoint holds " + std::to_string(s.run.begun) + ")");
  RunState& R = s.run;
  if (resume && R.parameters != d.parameters) {
    // Allowed (a run continued with a smaller dt_max after a fault, say), but said.
    auto text = [](const std::vector<std::pair<std::string, std::string>>& ps) {
      std::string t;
      for (const auto& [k, v] : ps) t += (t.empty() ? "" : " ") + k + "=" + v;
      return t.empty() ? std::string("none") : t;
    };
    if (s.progress_line_open) std::fputc('\n', stderr);
    s.progress_line_open = false;
    std::fprintf(stderr, "note: restart: the case's parameters differ from those of the run that wrote the checkpoint "
                 "(then: %s; now: %s)\n", text(R.parameters).c_str(), text(d.parameters).c_str());
  }
  const double wall0 = omp_get_wtime();
  // Each inlet's blocked time before this run (a resumed run: before the restart), for the note
  // at its end.
  std::vector<double> blocked0(s.inlet_defs.size(), 0.0);
  for (std::size_t k = 0; k < s.inlet_defs.size(); ++k) blocked0[k] = s.inlet_state(static_cast<int>(k)).totals.blocked;
  Sequence& seq = s.sequence;
  // A staged sequence: this run writes on in the file of the scene's previous run. Its first frame
  // replaces that run's last one when they fall on the same time (the scene changed between the
  // stages: the file shows it as it is now; readers refuse two frames at one time).
  int keep_frames = 0;
  if (d.append && !resume) {
    if (d.output.empty()) throw ConfigError("run.append: expected an output file to write on in, got none");
    if (seq.output.empty())
      throw ConfigError("run.append: the scene's previous run wrote no output file (append continues the file of the "
                        "previous scene:run; give the first stage output = \"" + d.output + "\" without append)");
    if (seq.output != d.output)
      throw ConfigError("run.append: expected the previous run's output \"" + seq.output + "\", got \"" + d.output + "\"");
    keep_frames = seq.frames - (seq.last_frame >= s.clock.time ? 1 : 0);
  }
  if (!s.inlet_defs.empty() && !resume) s.check_inlets(std::min(s.def.dt_max, s.clock.dt_limit));
  s.retries_override = d.on_fault == "stop" ? 0 : -1;
  if (!resume) {
    R = RunState{};
    R.begun = call + 1;
    R.t_start = s.clock.time;
    R.step0 = s.clock.steps;
    R.next_frame = s.clock.time + d.output_every;
    R.next_checkpoint = d.checkpoint_every > 0 ? s.clock.time + d.checkpoint_every : HUGE_VAL;
    io::StageRecord stage;
    stage.name = d.stage.empty() ? "stage " + std::to_string(call + 1) : d.stage;
    stage.t_start = stage.t_end = s.clock.time;
    stage.first_frame = d.output.empty() ? -1 : keep_frames;
    if (!d.append) seq.first_stage = static_cast<int>(seq.stages.size());
    else if (keep_frames < seq.frames && !seq.stages.empty()) seq.stages.back().frames -= 1;  // its last frame is replaced
    seq.stages.push_back(stage);
    R.totals.stage = stage.name;
  }
  R.parameters = d.parameters;
  R.in_progress = true;
  RunReport& rep = R.totals;
  rep.restarted = resume;
  // The stages this run's file holds, with this one's end and frame count so far.
  auto stages_of_file = [&] {
    io::StageRecord& cur = seq.stages.back();
    cur.t_end = s.clock.time;
    cur.frames = cur.first_frame < 0 ? 0 : R.frames - cur.first_frame;
    return std::vector<io::StageRecord>(seq.stages.begin() + seq.first_stage, seq.stages.end());
  };
  struct Running {  // the scene may not change while it runs (also on the error path)
    bool& flag;
    explicit Running(bool& f) : flag(f) { flag = true; }
    ~Running() { flag = false; }
  } running_guard(s.running);
  std::optional<io::RunWriter> writer;
  if (!d.output.empty()) {
    if (resume) {
      writer.emplace(d.output, io::RunWriter::Continue{R.frames});
      writer->set_attribute("status", "running");
    } else if (d.append) {
      writer.emplace(d.output, io::RunWriter::Continue{keep_frames});
      writer->set_attribute("status", "running");
      writer->set_attribute("stage", seq.stages.back().name);
      writer->set_attribute("particles", double(s.p.size()));
      writer->set_attribute("fluid_particles", double(s.fluid_count));
      write_frame(*writer, *this, s.need_rheology);
      R.frames = writer->frames();
      R.last_frame = s.clock.time;
      writer->set_stages(stages_of_file());
    } else {
      writer.emplace(d.output, d.case_name, s.def.dim, s.def.spacing);
      for (const auto& [k, v] : d.parameters) writer->set_parameter(k, v);
      writer->set_attribute("t_end", d.t_end);
      writer->set_attribute("stop", d.stop);
      writer->set_attribute("particles", double(s.p.size()));
      writer->set_attribute("fluid_particles", double(s.fluid_count));
      writer->set_attribute("status", "running");
      write_frame(*writer, *this, s.need_rheology);
      R.frames = writer->frames();
      R.last_frame = s.clock.time;
      writer->set_attribute("stage", seq.stages.back().name);
      writer->set_stages(stages_of_file());
    }
  }
  std::optional<io::CsvSeries> csv;
  auto sample = [&] {
    std::vector<double> row{s.clock.time};
    const std::vector<double> v = probes->sample();
    if (v.size() != probes->columns.size())
      throw ConfigError("probes: expected " + std::to_string(probes->columns.size()) + " values, got " +
                        std::to_string(v.size()));
    row.insert(row.end(), v.begin(), v.end());
    if (csv) csv->row(row);
    R.probe_rows.push_back(std::move(row));
    R.last_probe = s.clock.time;
  };
  if (probes) {
    rep.probe_columns.assign(1, "t");
    rep.probe_columns.insert(rep.probe_columns.end(), probes->columns.begin(), probes->columns.end());
    if (!probes->csv.empty()) {
      csv.emplace(probes->csv, rep.probe_columns);
      for (const auto& row : R.probe_rows) csv->row(row);  // a continued run: the rows so far
      rep.probes_csv = probes->csv;
    }
    if (!resume) {
      sample();
      R.next_probe = s.clock.time + probes->every;
    }
  }
  auto checkpoint = [&] {
    const double saved = R.wall_before;
    R.wall_before += omp_get_wtime() - wall0;
    rep.checkpoints += 1;
    s.write_checkpoint(d.checkpoint_file);
    R.wall_before = saved;
  };
  // On a terminal the progress line is rewritten in place every progress_every seconds; into a file
  // or a pipe a line is written at most every 10 s of wall time (a long run's log stays readable).
  const bool tty = isatty(fileno(stderr)) != 0;
  const double progress_every = tty ? d.progress_every : std::max(d.progress_every, 10.0);
  double next_progress = wall0 + progress_every;
  double next_wall_checkpoint = d.checkpoint_wall_every > 0 ? wall0 + d.checkpoint_wall_every : HUGE_VAL;
  // The estimate of the time left extrapolates this process's pace: from the time it began (or
  // resumed) at, not from the run's start, whose wall time an earlier process spent.
  const double t_resumed = s.clock.time;
  // stop = "still" (docs/scripting.md, "When has a flow stopped?"): windows of still_window follow
  // each other from rest_min_time; at a window's end the largest displacement of a fluid particle
  // since its start and the yielded share of the yield-stress fluid are judged, and a new window
  // starts from the positions then. True: the window just ended was at rest.
  auto still = [&]() {
    const double t = s.clock.time;
    const long n = static_cast<long>(s.p.size());
    auto anchor = [&] {
      for (long i = 0; i < n; ++i) s.p.rest_anchor[i] = s.p.position[i];
      R.still_anchor = t;
    };
    if (t < d.rest_min_time - 1e-12) return false;
    if (std::isnan(R.still_anchor)) { anchor(); return false; }
    if (t < R.still_anchor + d.still_window - 1e-9 * d.still_window) return false;
    double worst = 0;
    long plastic = 0, yielded = 0;
#pragma omp parallel for schedule(static) reduction(max : worst) reduction(+ : plastic, yielded)
    for (long i = 0; i < n; ++i) {
      if (s.p.kind[i] != ParticleKind::fluid || !s.p.active[i]) continue;
      worst = std::max(worst, s.domain.delta(s.p.rest_anchor[i], s.p.position[i]).squaredNorm());
      const auto b = static_cast<rheology::Branch>(s.p.branch[i]);
      if (b != rheology::Branch::newtonian) ++plastic;
      if (b == rheology::Branch::yielded) ++yielded;
    }
    rep.still_since = R.still_anchor;
    rep.still_displacement = std::sqrt(worst) / s.def.spacing;
    rep.still_yielded = plastic > 0 ? double(yielded) / double(plastic) : 0.0;
    const bool at_rest = rep.still_displacement < d.still_displacement && rep.still_yielded <= d.still_yielded;
    if (!at_rest) anchor();
    return at_rest;
  };
  try {
    while (true) {
      if (s.clock.time >= d.t_end - 1e-12) { rep.stop_reason = "time"; break; }
      if (d.max_steps >= 0 && s.clock.steps - R.step0 >= d.max_steps) { rep.stop_reason = "steps"; break; }
      const StepReport st = step();
      rep.viscosity_iterations += st.viscosity_iterations;
      rep.pressure_iterations += st.pressure_iterations;
      rep.rejected += st.rejected;
      rep.neighbour_builds += st.neighbour_rebuild;
      rep.removed += st.removed;
      rep.poured += st.poured;
      rep.drained += st.drained;
      rep.t_neighbours += st.t_neighbours;
      rep.t_rheology += st.t_rheology;
      rep.t_viscosity += st.t_viscosity;
      rep.t_pressure += st.t_pressure;
      rep.t_other += st.t_other;
      bool is_steady = false;
      if (probes && s.clock.time >= R.next_probe - 1e-9 * probes->every) {
        sample();
        while (R.next_probe <= s.clock.time + 1e-9 * probes->every) R.next_probe += probes->every;
        if (!steady_cols.empty()) is_steady = steady(R.probe_rows, steady_cols, d, rep.steady_since, rep.steady_rates);
      }
      // Judged (and the next window anchored) before the frame and the checkpoint of this step, so a
      // checkpoint written at a window's end holds the new window.
      const bool is_still = d.stop == "still" && still();
      const bool go_on = on_step ? on_step(st) : true;
      if (writer && s.clock.time >= R.next_frame - 1e-12) {
        write_frame(*writer, *this, s.need_rheology);
        R.frames = writer->frames();
        R.last_frame = s.clock.time;
        while (R.next_frame <= s.clock.time + 1e-12) R.next_frame += d.output_every;
      }
      const double now = omp_get_wtime();
      // (none at the end time: the run's final checkpoint follows)
      if (!d.checkpoint_file.empty() && s.clock.time < d.t_end - 1e-12 &&
          (s.clock.time >= R.next_checkpoint - 1e-12 || now >= next_wall_checkpoint)) {
        while (R.next_checkpoint <= s.clock.time + 1e-12) R.next_checkpoint += d.checkpoint_every;
        checkpoint();
        next_wall_checkpoint = d.checkpoint_wall_every > 0 ? omp_get_wtime() + d.checkpoint_wall_every : HUGE_VAL;
      }
      if (d.progress && now >= next_progress) {
        const double done = (s.clock.time - t_resumed) / (d.t_end - t_resumed);
        const double left = done > 0 ? (now - wall0) * (1 - done) / done : NAN;
        char rej[48] = "";
        if (rep.rejected > 0) std::snprintf(rej, sizeof rej, "  rejected %ld", rep.rejected);
        std::fprintf(stderr, "%st = %.4f / %.4g s  step %ld  dt %.2e s  |u|max %.3g m/s  iter v/p %d/%d%s  wall %s  left %s%s%s",
                     tty ? "\r\033[K" : "", s.clock.time, d.t_end, s.clock.steps, st.dt, st.max_speed,
                     st.viscosity_iterations, st.pressure_iterations, rej, hms(R.wall_before + now - wall0).c_str(),
                     hms(left).c_str(), d.stop == "rest" || d.stop == "still" ? " (or at rest)" : "", tty ? "" : "\n");
        std::fflush(stderr);
        s.progress_line_open = tty;
        next_progress = now + progress_every;
      }
      if (!go_on) { rep.stop_reason = "callback"; break; }
      if (is_steady) { rep.stop_reason = "steady"; break; }
      if (is_still) { rep.stop_reason = "still"; break; }
      if (d.stop == "rest" && s.clock.time >= d.rest_min_time) {
        const double ke_per_mass = st.kinetic_energy / (double(s.fluid_count) * std::pow(s.def.spacing, s.def.dim) *
                                                        s.wall_density);
        if (ke_per_mass < d.rest_energy) { rep.stop_reason = "rest"; break; }
      }
    }
    if (probes && R.last_probe < s.clock.time) sample();
  } catch (const std::exception& e) {
    s.retries_override = -1;
    if (s.progress_line_open) std::fputc('\n', stderr);
    s.progress_line_open = false;
    // A failed step left the state as it was before it (the step is a transaction): that last good
    // state is written as a frame (its derived fields are those of the failed attempt) and, with
    // a checkpoint file, as a checkpoint to continue from (with a smaller dt_max, say).
    const bool fault = dynamic_cast<const NumericalError*>(&e) || dynamic_cast<const SolverError*>(&e);
    if (writer) {
      try {
        if (fault && s.clock.time > R.last_frame) {
          write_frame(*writer, *this, s.need_rheology);
          R.frames = writer->frames();
          R.last_frame = s.clock.time;
        }
        if (fault) {
          writer->set_attribute("fault", e.what());
          writer->set_attribute("fault_time", s.clock.time);
          writer->set_attribute("fault_step", double(s.clock.steps + 1));
        }
        writer->set_attribute("status", std::string("error: ") + e.what());
        writer->close(R.wall_before + omp_get_wtime() - wall0);
      } catch (const std::exception& w) {
        std::fprintf(stderr, "warning: could not record the error in %s: %s\n", d.output.c_str(), w.what());
      }
    }
    if (fault && !d.checkpoint_file.empty()) {
      try {
        checkpoint();
      } catch (const std::exception& w) {
        std::fprintf(stderr, "warning: could not write the checkpoint %s: %s\n", d.checkpoint_file.c_str(), w.what());
      }
    }
    throw;
  }
  s.retries_override = -1;
  rep.steps = s.clock.steps - R.step0;
  rep.time = s.clock.time;
  if (writer) {
    // The final state, unless it is the last frame already (a repeated time confuses readers).
    if (writer->frames() == 0 || s.clock.time > R.last_frame) {
      write_frame(*writer, *this, s.need_rheology);
      R.last_frame = s.clock.time;
    }
    R.frames = writer->frames();
    rep.frames = R.frames;
    rep.output = writer->path();
  }
  rep.probe_rows = R.probe_rows;
  stages_of_file();  // this stage's end time and frames
  if (writer) {
    seq.output = d.output;
    seq.frames = R.frames;
    seq.last_frame = R.last_frame;
  } else {
    seq.output.clear();
    seq.frames = 0;
  }
  R.in_progress = false;
  rep.wall_time = R.wall_before + omp_get_wtime() - wall0;
  s.finished.push_back(rep);
  if (!d.checkpoint_file.empty()) {
    rep.checkpoints += 1;
    s.finished.back().checkpoints = rep.checkpoints;
    s.write_checkpoint(d.checkpoint_file);
  }
  rep.wall_time = R.wall_before + omp_get_wtime() - wall0;
  if (writer) {
    writer->set_stages(stages_of_file());
    writer->set_attribute("status", "finished: " + rep.stop_reason);
    writer->set_attribute("steps", double(rep.steps));
    writer->set_attribute("removed_particles", double(s.removed_count));
    writer->set_attribute("removed_volume_m3", s.removed_volume);
    if (!s.inlets.empty() || !s.outlets.empty()) {
      double poured = 0, drained = 0;
      for (const auto& in : s.inlets) poured += in.totals.poured;
      for (const auto& out : s.outlets) drained += out.totals.volume;
      writer->set_attribute("poured_volume_m3", poured);
      writer->set_attribute("drained_volume_m3", drained);
    }
    writer->close(rep.wall_time);
  }
  if (s.progress_line_open) std::fputc('\n', stderr);
  s.progress_line_open = false;
  const char* unit = s.def.dim == 2 ? "m^2 (per metre)" : "m^3";
  for (std::size_t k = 0; k < blocked0.size() && s.progress_warnings; ++k) {
    const InletTotals& t = s.inlet_state(static_cast<int>(k)).totals;
    if (t.blocked > blocked0[k])
      std::fprintf(stderr, "note: inlet '%s': its exit was blocked by fluid in front of it for %.3g s of this run "
                   "(it owed a whole layer or more after those steps; at most %.3g %s); it owes %.3g %s now\n",
                   s.inlet_defs[k].name.c_str(), t.blocked - blocked0[k], t.owed_max, unit, t.owed, unit);
  }
  if (d.progress) {
    char removed[96] = "";
    if (rep.removed > 0) std::snprintf(removed, sizeof removed, ", %ld particles went over the top", rep.removed);
    std::fprintf(stderr, "done: t = %.4f s, %ld steps (%ld neighbour builds, %ld rejected%s), wall %s, stop: %s\n",
                 s.clock.time, rep.steps, rep.neighbour_builds, rep.rejected, removed, hms(rep.wall_time).c_str(),
                 rep.stop_reason.c_str());
  }
  RunReport out = rep;
  R.totals = RunReport{};
  return out;
}

}  // namespace scc
