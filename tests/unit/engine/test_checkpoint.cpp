// Checkpoint and restart: a run stopped at a step and continued from its checkpoint writes the
// same frames (every dataset bit for bit), the same probe rows and ends in the same state as the
// run that was never stopped; also when it stops inside the second of two runs (a staged
// sequence). And a run killed (SIGKILL) at random moments leaves an HDF5 file whose frames all read
// back and a probe CSV of whole rows.
#include <doctest/doctest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "scc/core/error.hpp"
#include "scc/sim/scene.hpp"
#include "tank.hpp"

using namespace scc;
namespace fs = std::filesystem;

namespace {

// A 2D dam break of VGM concrete (its shear strain is history) with a rigid 2 x 2 aggregate in it,
// in a tank of 3 layers of wall particles.
std::unique_ptr<Scene> dam_scene(int threads = 2) {
  const double l0 = 0.01;
  SceneDef d;
  d.dim = 2;
  d.spacing = l0;
  d.gravity = Vec3(0, -9.81, 0);
  d.threads = threads;
  d.dt_max = 0.002;
  auto s = std::make_unique<Scene>(d);
  const BoundaryParticles w = test::open_tank_walls(40, 25, l0);
  WallDef wd;
  wd.name = "tank";
  s->add_wall(wd, w);
  rheology::VgmSimplified vgm;
  vgm.basic_viscosity = 20;
  vgm.water_cohesion = 5;
  const int m = s->add_material(MaterialDef{"concrete", 2300, vgm});
  std::vector<Vec3> fluid, body;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) {
      const Vec3 x((i + 0.5) * l0, (j + 0.5) * l0, 0.0);
      ((i == 6 || i == 7) && (j == 8 || j == 9) ? body : fluid).push_back(x);
    }
  s->add_fluid(m, fluid);
  s->add_body(m, body);
  return s;
}

// The flow front (largest x of the fluid), as a probe.
ProbeSpec front_probe(const Scene& s, const std::string& csv) {
  ProbeSpec pr;
  pr.every = 0.01;
  pr.columns = {"front", "body_y"};
  pr.csv = csv;
  pr.sample = [&s] {
    const Particles& p = s.particles();
    double front = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == ParticleKind::fluid) front = std::max(front, p.position[i].x());
    return std::vector<double>{front, s.body_centre(0).y()};
  };
  return pr;
}

RunDef run_def(const fs::path& dir, double t_end, const std::string& name) {
  RunDef d;
  d.t_end = t_end;
  d.output = (dir / (name + ".h5")).string();
  d.output_every = 0.01;
  d.progress = false;
  d.checkpoint_file = (dir / (name + ".ckpt.h5")).string();
  d.checkpoint_every = 0.02;
  return d;
}

struct Stop {};  // thrown by on_step to stop a run the way a kill would, after step `at`

// Every frame's datasets of two run files, compared byte for byte.
void check_same_frames(const std::string& a, const std::string& b, int expect_frames) {
  hid_t fa = H5Fopen(a.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), fb = H5Fopen(b.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(fa >= 0);
  REQUIRE(fb >= 0);
  int frames = 0;
  for (;; ++frames) {
    char name[32];
    std::snprintf(name, sizeof name, "/frames/%05d", frames);
    const bool ea = H5Lexists(fa, name, H5P_DEFAULT) > 0, eb = H5Lexists(fb, name, H5P_DEFAULT) > 0;
    REQUIRE(ea == eb);
    if (!ea) break;
    hid_t ga = H5Gopen2(fa, name, H5P_DEFAULT), gb = H5Gopen2(fb, name, H5P_DEFAULT);
    for (const char* ds : {"position", "velocity", "pressure", "kind", "viscosity", "shear_strain", "body", "id"}) {
      hid_t da = H5Dopen2(ga, ds, H5P_DEFAULT), db = H5Dopen2(gb, ds, H5P_DEFAULT);
      REQUIRE(da >= 0);
      REQUIRE(db >= 0);
      const hsize_t na = H5Dget_storage_size(da), nb = H5Dget_storage_size(db);
      hid_t sa = H5Dget_space(da), sb = H5Dget_space(db);
      const hssize_t ca = H5Sget_simple_extent_npoints(sa), cb = H5Sget_simple_extent_npoints(sb);
      REQUIRE(ca == cb);
      std::vector<double> va(static_cast<std::size_t>(ca)), vb(static_cast<std::size_t>(cb));
      H5Dread(da, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, va.data());
      H5Dread(db, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, vb.data());
      long differ = 0;
      for (std::size_t k = 0; k < va.size(); ++k) differ += std::memcmp(&va[k], &vb[k], sizeof(double)) != 0;
      INFO("frame " << frames << " dataset " << ds);
      CHECK(differ == 0);
      (void)na;
      (void)nb;
      H5Sclose(sa);
      H5Sclose(sb);
      H5Dclose(da);
      H5Dclose(db);
    }
    H5Gclose(ga);
    H5Gclose(gb);
  }
  CHECK(frames == expect_frames);
  H5Fclose(fa);
  H5Fclose(fb);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void check_same_state(const Scene& a, const Scene& b) {
  const Particles &p = a.particles(), &q = b.particles();
  REQUIRE(p.size() == q.size());
  long differ = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    differ += p.position[i] != q.position[i] || p.velocity[i] != q.velocity[i] || p.pressure[i] != q.pressure[i] ||
              p.shear_strain[i] != q.shear_strain[i];
  CHECK(differ == 0);
  CHECK(a.time() == b.time());
  CHECK(a.steps() == b.steps());
  CHECK(a.body_centre(0) == b.body_centre(0));
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("scc_ckpt_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("a run continued from its checkpoint gives the output of the run never stopped") {
  const fs::path dir = fresh_dir("one");
  auto ref = dam_scene();
  const RunDef dref = run_def(dir, 0.1, "ref");
  const ProbeSpec pref = front_probe(*ref, (dir / "ref.csv").string());
  const RunReport rref = ref->run(dref, {}, &pref);
  REQUIRE(rref.frames == 11);
  REQUIRE(rref.checkpoints == 5);  // at 0.02, 0.04, 0.06, 0.08 and the end
  for (long stop_at : {7L, 23L, 34L, 47L}) {
    CAPTURE(stop_at);
    auto a = dam_scene();
    RunDef d = run_def(dir, 0.1, "cut");
    const ProbeSpec pa = front_probe(*a, (dir / "cut.csv").string());
    CHECK_THROWS_AS(a->run(d, [&](const StepReport& r) {
      if (r.step == stop_at) throw Stop{};
      return true;
    }, &pa), Stop);
    REQUIRE(a->time() < 0.1);
    auto b = dam_scene();
    d.restart = d.checkpoint_file;
    const ProbeSpec pb = front_probe(*b, (dir / "cut.csv").string());
    if (a->time() < 0.02 - 1e-9) {
      // stopped before the first checkpoint: there is none to continue from
      CHECK_THROWS_AS(b->run(d, {}, &pb), IoError);
      continue;
    }
    const RunReport rb = b->run(d, {}, &pb);
    CHECK(rb.restarted);
    CHECK(rb.frames == rref.frames);
    CHECK(rb.steps == rref.steps);
    CHECK(rb.probe_rows == rref.probe_rows);
    check_same_state(*ref, *b);
    check_same_frames(dref.output, d.output, rref.frames);
    CHECK(read_text((dir / "cut.csv").string()) == read_text((dir / "ref.csv").string()));
    fs::remove(d.checkpoint_file);
  }
  fs::remove_all(dir);
}

TEST_CASE("a staged sequence stopped in its second run continues there") {
  const fs::path dir = fresh_dir("two");
  auto ref = dam_scene();
  const RunReport r1 = ref->run(run_def(dir, 0.04, "ref1"));
  const RunReport r2 = ref->run(run_def(dir, 0.08, "ref2"));
  auto a = dam_scene();
  a->run(run_def(dir, 0.04, "cut1"));
  RunDef d2 = run_def(dir, 0.08, "cut2");
  d2.checkpoint_every = 0.01;
  CHECK_THROWS_AS(a->run(d2, [&](const StepReport& r) {
    if (r.time > 0.065) throw Stop{};
    return true;
  }), Stop);
  auto b = dam_scene();
  RunDef d1 = run_def(dir, 0.04, "cut1");
  d1.restart = d2.checkpoint_file;
  const RunReport b1 = b->run(d1);  // ended before the checkpoint: its report comes back
  CHECK(b1.restarted);
  CHECK(b1.steps == r1.steps);
  CHECK(b1.time == r1.time);
  d2.restart = d2.checkpoint_file;
  const RunReport b2 = b->run(d2);
  CHECK(b2.restarted);
  CHECK(b2.steps == r2.steps);
  check_same_state(*ref, *b);
  check_same_frames((dir / "ref2.h5").string(), d2.output, r2.frames);
  fs::remove_all(dir);
}

TEST_CASE("a checkpoint of another scene is refused with the reason") {
  const fs::path dir = fresh_dir("other");
  auto a = dam_scene();
  RunDef d = run_def(dir, 0.004, "a");
  a->run(d);
  SceneDef other;
  other.dim = 2;
  other.spacing = 0.02;
  Scene b(other);
  b.add_material(MaterialDef{"water", 1000, rheology::Newtonian{1e-3}});
  b.add_fluid(0, std::vector<Vec3>{Vec3(0, 0, 0)});
  RunDef db = d;
  db.restart = d.checkpoint_file;
  db.output.clear();
  db.checkpoint_file.clear();
  try {
    b.run(db);
    FAIL("expected an error");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).find("is not of this scene (spacing)") != std::string::npos);
  }
  fs::remove_all(dir);
}

// A child runs a case that writes a frame and a probe row every step and a checkpoint every two;
// the parent kills it with SIGKILL at a random moment; every frame the run file lists must read
// back, the CSV must hold whole rows, and the checkpoint (if one was written) must open.
TEST_CASE("a run killed at random moments leaves readable output") {
  const fs::path dir = fresh_dir("kill");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // a frame cut by the kill fails to open quietly
  std::mt19937 rng(12345);
  int killed_with_frames = 0;
  for (int trial = 0; trial < 20; ++trial) {
    CAPTURE(trial);
    const std::string h5 = (dir / "k.h5").string(), csv = (dir / "k.csv").string(),
                      ck = (dir / "k.ckpt.h5").string();
    fs::remove(h5);
    fs::remove(csv);
    fs::remove(ck);
    fs::remove_all(dir / "k.frames");  // the last trial's frames, which the wait below would count
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      try {
        auto s = dam_scene(1);  // one thread: libgomp's pool does not survive a fork
        RunDef d;
        d.t_end = 10;
        d.output = h5;
        d.output_every = 1e-6;  // every step
        d.progress = false;
        d.checkpoint_file = ck;
        d.checkpoint_every = 0.004;  // every second step
        const ProbeSpec pr = front_probe(*s, csv);
        s->run(d, {}, &pr);
      } catch (...) {
      }
      ::_exit(0);
    }
    // The kill comes at a random moment once the run is going (two frames written, at most 60 s of
    // waiting): the same spread of moments on a fast machine and under a sanitizer.
    const fs::path frames = dir / "k.frames";
    for (int wait = 0; wait < 6000; ++wait) {
      std::error_code ec;
      int count = 0;
      if (fs::is_directory(frames, ec))
        for (const auto& e : fs::directory_iterator(frames, ec)) count += e.path().extension() == ".h5";
      if (count >= 2) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::uniform_int_distribution<int> ms(0, 400);
    std::this_thread::sleep_for(std::chrono::milliseconds(ms(rng)));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    REQUIRE(WIFSIGNALED(status));
    if (!fs::exists(h5)) continue;  // killed before the file was made
    hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    INFO("the file does not open after a kill");
    REQUIRE(f >= 0);
    hid_t g = H5Gopen2(f, "/frames", H5P_DEFAULT);
    INFO("its /frames group does not open after a kill");
    REQUIRE(g >= 0);
    H5G_info_t info;
    REQUIRE(H5Gget_info(g, &info) >= 0);
    int whole = 0;
    for (hsize_t k = 0; k < info.nlinks; ++k) {
      char name[16];
      std::snprintf(name, sizeof name, "%05d", static_cast<int>(k));
      hid_t fr = H5Gopen2(g, name, H5P_DEFAULT);
      if (fr < 0) continue;
      hid_t ds = H5Dopen2(fr, "position", H5P_DEFAULT);
      if (ds >= 0) {
        hid_t sp = H5Dget_space(ds);
        std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp)));
        if (H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0) ++whole;
        H5Sclose(sp);
        H5Dclose(ds);
      }
      H5Gclose(fr);
    }
    H5Gclose(g);
    H5Fclose(f);
    // Every frame the run file lists reads back (frames are separate files, renamed when whole).
    CHECK(whole == static_cast<int>(info.nlinks));
    killed_with_frames += whole > 1;
    if (fs::exists(csv)) {
      const std::string text = read_text(csv);
      CHECK((text.empty() || text.back() == '\n'));
    }
    if (fs::exists(ck)) {
      hid_t c = H5Fopen(ck.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      CHECK(c >= 0);
      if (c >= 0) H5Fclose(c);
    }
  }
  CHECK(killed_with_frames >= 15);  // the kills came in the middle of the run
  fs::remove_all(dir);
}

TEST_CASE("stop = steady ends a run once the watched probes stop changing") {
  auto s = dam_scene(1);
  RunDef d;
  d.t_end = 10;
  d.progress = false;
  d.stop = "steady";
  d.steady_window = 0.02;
  d.steady_rate = 0.5;  // per s
  d.steady_columns = "settling";
  ProbeSpec pr;
  pr.every = 0.002;
  pr.columns = {"settling", "ramp"};
  // settling = exp(-t / 0.01): its rate -100 e^{-t/0.01} is below 0.5 in size once t > 0.053 s
  pr.sample = [&s] { return std::vector<double>{std::exp(-s->time() / 0.01), s->time()}; };
  const RunReport r = s->run(d, {}, &pr);
  CHECK(r.stop_reason == "steady");
  CHECK(r.time > 0.053);
  CHECK(r.time < 0.09);
  CHECK(r.steady_since == doctest::Approx(r.time - 0.02).epsilon(0.1));
  REQUIRE(r.steady_rates.size() == 1);
  CHECK(std::abs(r.steady_rates[0]) < 0.5);
  // The ramp (rate 1 per s) never gets steady: watching it too runs to t_end or the step cap.
  auto t = dam_scene(1);
  d.steady_columns = "settling, ramp";
  d.max_steps = 60;
  pr.sample = [&t] { return std::vector<double>{std::exp(-t->time() / 0.01), t->time()}; };
  CHECK(t->run(d, {}, &pr).stop_reason == "steps");
  d.steady_columns = "nothing";
  CHECK_THROWS_WITH_AS(t->run(d, {}, &pr), doctest::Contains("expected probe columns (settling, ramp)"), ConfigError);
  CHECK_THROWS_WITH_AS(t->run(d), doctest::Contains("give a probe series"), ConfigError);
}
