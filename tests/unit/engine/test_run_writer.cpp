// RunWriter and CsvSeries: write a run, read it back with the HDF5 C API, check the XDMF and CSV.
#include <doctest/doctest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "scc/core/error.hpp"
#include "scc/io/run_writer.hpp"

namespace fs = std::filesystem;
using scc::Vec3;

namespace {

// A fresh, empty directory per test case, removed again when the test case ends.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("scc_test_run_writer_" + std::to_string(::getpid()) + "_" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Reads a whole dataset; `dims` receives its shape.
template <class T>
std::vector<T> read_dataset(hid_t file, const std::string& name, hid_t mem_type, std::vector<hsize_t>& dims) {
  hid_t dset = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  REQUIRE_MESSAGE(dset >= 0, doctest::String(name.c_str()));
  hid_t space = H5Dget_space(dset);
  const int rank = H5Sget_simple_extent_ndims(space);
  dims.assign(static_cast<std::size_t>(rank), 0);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  std::vector<T> values(count);
  if (count > 0) REQUIRE(H5Dread(dset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
  H5Sclose(space);
  H5Dclose(dset);
  return values;
}

double read_double_attr(hid_t file, const std::string& object, const std::string& name) {
  hid_t attr = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE_MESSAGE(attr >= 0, doctest::String((object + " @" + name).c_str()));
  double value = -1;
  REQUIRE(H5Aread(attr, H5T_NATIVE_DOUBLE, &value) >= 0);
  H5Aclose(attr);
  return value;
}

long long read_int_attr(hid_t file, const std::string& object, const std::string& name) {
  hid_t attr = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE_MESSAGE(attr >= 0, doctest::String((object + " @" + name).c_str()));
  hid_t type = H5Aget_type(attr);
  CHECK(H5Tget_class(type) == H5T_INTEGER);
  H5Tclose(type);
  long long value = -1;
  REQUIRE(H5Aread(attr, H5T_NATIVE_LLONG, &value) >= 0);
  H5Aclose(attr);
  return value;
}

std::string read_string_attr(hid_t file, const std::string& object, const std::string& name) {
  hid_t attr = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE_MESSAGE(attr >= 0, doctest::String((object + " @" + name).c_str()));
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  char* text = nullptr;
  REQUIRE(H5Aread(attr, type, &text) >= 0);
  std::string value = text ? text : "";
  H5free_memory(text);
  H5Tclose(type);
  H5Aclose(attr);
  return value;
}

// Number of links (frames) in a group.
hsize_t group_size(hid_t file, const std::string& group) {
  hid_t g = H5Gopen2(file, group.c_str(), H5P_DEFAULT);
  REQUIRE(g >= 0);
  H5G_info_t info;
  REQUIRE(H5Gget_info(g, &info) >= 0);
  H5Gclose(g);
  return info.nlinks;
}

struct Particles {
  std::vector<Vec3> position, velocity;
  std::vector<double> pressure, viscosity;
  std::vector<std::int8_t> kind;

  explicit Particles(int n, double shift) {
    for (int i = 0; i < n; ++i) {
      position.emplace_back(0.1 * i + shift, -0.2 * i, 1.0 / (i + 3));
      velocity.emplace_back(i, 2.0 * i + shift, -0.5);
      pressure.push_back(1000.0 * i + 0.125 + shift);
      viscosity.push_back(1e-3 * (i + 1) + shift);
      kind.push_back(static_cast<std::int8_t>(i % 3));
    }
  }
  scc::io::FrameView view(double time, long step) const {
    scc::io::FrameView f;
    f.time = time;
    f.step = step;
    f.position = position;
    f.velocity = velocity;
    f.pressure = pressure;
    f.kind = kind;
    f.extra.push_back({"viscosity", viscosity});
    return f;
  }
};

void check_frame(hid_t file, const std::string& group, const Particles& p) {
  const std::size_t n = p.position.size();
  std::vector<hsize_t> dims;
  const auto pos = read_dataset<double>(file, group + "/position", H5T_NATIVE_DOUBLE, dims);
  REQUIRE(dims == std::vector<hsize_t>{n, 3});
  const auto vel = read_dataset<double>(file, group + "/velocity", H5T_NATIVE_DOUBLE, dims);
  REQUIRE(dims == std::vector<hsize_t>{n, 3});
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      CHECK(pos[3 * i + c] == p.position[i][c]);
      CHECK(vel[3 * i + c] == p.velocity[i][c]);
    }
  }
  CHECK(read_dataset<double>(file, group + "/pressure", H5T_NATIVE_DOUBLE, dims) == p.pressure);
  CHECK(dims == std::vector<hsize_t>{n});
  CHECK(read_dataset<std::int8_t>(file, group + "/kind", H5T_NATIVE_INT8, dims) == p.kind);
  CHECK(dims == std::vector<hsize_t>{n});
  CHECK(read_dataset<double>(file, group + "/viscosity", H5T_NATIVE_DOUBLE, dims) == p.viscosity);
}

}  // namespace

TEST_CASE("run_writer: two frames with different particle counts read back equal") {
  const TempDir tmp("frames");
  const fs::path& dir = tmp.path;
  const std::string path = (dir / "sub" / "run.h5").string();  // "sub" does not exist yet
  const Particles first(4, 0.0), second(7, 0.5);
  {
    scc::io::RunWriter writer(path, "lbox", 3, 0.005);
    CHECK(writer.path() == path);
    CHECK(writer.xdmf_path() == (dir / "sub" / "run.xmf").string());
    writer.set_attribute("note", "two frames");
    writer.set_attribute("rho", 2300.0);
    writer.set_parameter("viscosity", "0.1");
    writer.set_parameter("viscosity", "0.2");  // replaced, not duplicated
    writer.write_frame(first.view(0.0, 0));
    writer.write_frame(second.view(0.25, 40));
    CHECK(writer.frames() == 2);
    writer.close(12.5);
    writer.close(99.0);  // idempotent: the first wall time stays
    CHECK(writer.frames() == 2);
    CHECK_THROWS_AS(writer.write_frame(first.view(0.5, 80)), scc::IoError);
  }

  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  CHECK(group_size(file, "/frames") == 2);
  check_frame(file, "/frames/00000", first);
  check_frame(file, "/frames/00001", second);
  CHECK(read_double_attr(file, "/frames/00000", "time") == 0.0);
  CHECK(read_double_attr(file, "/frames/00001", "time") == 0.25);
  CHECK(read_int_attr(file, "/frames/00000", "step") == 0);
  CHECK(read_int_attr(file, "/frames/00001", "step") == 40);

  CHECK(read_string_attr(file, "/meta", "case") == "lbox");
  CHECK(!read_string_attr(file, "/meta", "version").empty());
  CHECK(read_int_attr(file, "/meta", "dim") == 3);
  CHECK(read_double_attr(file, "/meta", "spacing") == 0.005);
  const std::string created = read_string_attr(file, "/meta", "created");
  CHECK(created.size() == 20);  // 2024-01-02T03:04:05Z
  CHECK(created[10] == 'T');
  CHECK(read_double_attr(file, "/meta", "wall_time_s") == 12.5);
  CHECK(read_string_attr(file, "/meta", "note") == "two frames");
  CHECK(read_double_attr(file, "/meta", "rho") == 2300.0);
  CHECK(read_string_attr(file, "/meta/parameters", "viscosity") == "0.2");
  H5Fclose(file);

  const std::string xmf = read_text(dir / "sub" / "run.xmf");
  CHECK(xmf.find("<Xdmf Version=\"3.0\"") != std::string::npos);
  CHECK(xmf.find("CollectionType=\"Temporal\"") != std::string::npos);
  CHECK(xmf.find("run.h5:/frames/00000/position") != std::string::npos);
  CHECK(xmf.find("run.h5:/frames/00001/viscosity") != std::string::npos);
  CHECK(xmf.find("NumberOfElements=\"4\"") != std::string::npos);
  CHECK(xmf.find("NumberOfElements=\"7\"") != std::string::npos);
  CHECK(xmf.find("<Time Value=\"0.25\"/>") != std::string::npos);
  CHECK(xmf.find(dir.string()) == std::string::npos);  // relative reference: the pair can move
  CHECK(!fs::exists(dir / "sub" / "run.xmf.tmp"));
}

TEST_CASE("run_writer: a path without .h5 gets .xmf appended") {
  const TempDir tmp("ext");
  const fs::path& dir = tmp.path;
  scc::io::RunWriter writer((dir / "out.hdf").string(), "case", 2, 0.01);
  CHECK(writer.xdmf_path() == (dir / "out.hdf.xmf").string());
  CHECK(fs::exists(dir / "out.hdf.xmf"));  // written at creation, valid with no frame yet
}

TEST_CASE("run_writer: a frame without particles is stored but left out of the XDMF") {
  const TempDir tmp("empty");
  const fs::path& dir = tmp.path;
  const std::string path = (dir / "empty.h5").string();
  const Particles none(0, 0.0), some(2, 0.0);
  {
    scc::io::RunWriter writer(path, "empty", 2, 0.01);
    writer.write_frame(none.view(0.0, 0));
    writer.write_frame(some.view(0.5, 5));
    writer.close(0.1);
  }
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  check_frame(file, "/frames/00000", none);
  check_frame(file, "/frames/00001", some);
  H5Fclose(file);
  const std::string xmf = read_text(dir / "empty.xmf");
  CHECK(xmf.find("/frames/00000/") == std::string::npos);
  CHECK(xmf.find("empty.h5:/frames/00001/position") != std::string::npos);
}

TEST_CASE("run_writer: frames written before a crash stay readable") {
  const TempDir tmp("crash");
  const fs::path& dir = tmp.path;
  const std::string path = (dir / "crash.h5").string();
  const Particles p(5, 1.0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {  // the "simulation": writes two frames and dies without closing anything
    try {
      auto* writer = new scc::io::RunWriter(path, "crash", 3, 0.01);
      writer->write_frame(p.view(0.0, 0));
      writer->write_frame(p.view(0.1, 10));
    } catch (...) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  CHECK(group_size(file, "/frames") == 2);
  check_frame(file, "/frames/00001", p);
  CHECK(read_double_attr(file, "/meta", "wall_time_s") == 0.0);  // never closed
  H5Fclose(file);
  CHECK(read_text(dir / "crash.xmf").find("crash.h5:/frames/00001/kind") != std::string::npos);
}

TEST_CASE("run_writer: bad input is rejected before anything is written") {
  const TempDir tmp("bad");
  const fs::path& dir = tmp.path;
  CHECK_THROWS_AS(scc::io::RunWriter((dir / "a.h5").string(), "c", 4, 0.01), scc::ConfigError);
  CHECK_THROWS_AS(scc::io::RunWriter((dir / "a.h5").string(), "c", 3, 0.0), scc::ConfigError);

  scc::io::RunWriter writer((dir / "b.h5").string(), "c", 3, 0.01);
  Particles p(3, 0.0);
  scc::io::FrameView f = p.view(0.0, 0);
  f.pressure = std::span<const double>(p.pressure.data(), 2);
  CHECK_THROWS_WITH_AS(writer.write_frame(f), "frame.pressure: expected 3 values, got 2", scc::ConfigError);
  f = p.view(0.0, 0);
  f.extra.push_back({"pressure", p.viscosity});
  CHECK_THROWS_AS(writer.write_frame(f), scc::ConfigError);
  f = p.view(0.0, 0);
  f.extra[0].name = "a/b";
  CHECK_THROWS_AS(writer.write_frame(f), scc::ConfigError);
  CHECK(writer.frames() == 0);
  writer.write_frame(p.view(0.0, 0));  // still usable, and the first frame is 00000
  CHECK(writer.frames() == 1);
  writer.close(1.0);
  hid_t file = H5Fopen((dir / "b.h5").string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  CHECK(group_size(file, "/frames") == 1);
  check_frame(file, "/frames/00000", p);
  H5Fclose(file);
}

TEST_CASE("run_writer: an unwritable path throws IoError naming the path") {
  const TempDir tmp("unwritable");
  const fs::path& dir = tmp.path;
  std::ofstream(dir / "plain_file") << "not a directory";
  const std::string path = (dir / "plain_file" / "run.h5").string();
  try {
    scc::io::RunWriter writer(path, "c", 3, 0.01);
    FAIL("expected IoError");
  } catch (const scc::IoError& e) {
    CHECK(std::string(e.what()).find(path) != std::string::npos);
    CHECK(e.path == path);
  }
  // A directory stands where the file should be: the file, made under a temporary name, cannot be
  // renamed over it, and the error says so.
  const fs::path ro = dir / "is_a_directory.h5";
  fs::create_directories(ro);
  try {
    scc::io::RunWriter writer(ro.string(), "c", 3, 0.01);
    FAIL("expected IoError");
  } catch (const scc::IoError& e) {
    CHECK(std::string(e.what()).find(ro.string()) != std::string::npos);
    CHECK(std::string(e.what()).find("cannot rename") != std::string::npos);
  }
  const std::string csv = (dir / "plain_file" / "probe.csv").string();
  try {
    scc::io::CsvSeries series(csv, {"t", "h"});
    FAIL("expected IoError");
  } catch (const scc::IoError& e) {
    CHECK(std::string(e.what()).find(csv) != std::string::npos);
  }
}

TEST_CASE("csv_series: header, rows with %.10g, wrong row rejected") {
  const TempDir tmp("csv");
  const fs::path& dir = tmp.path;
  const std::string path = (dir / "probes" / "heights.csv").string();
  {
    scc::io::CsvSeries series(path, {"time", "h_I", "h,II"});
    CHECK(series.path() == path);
    series.row({0.0, 0.1, 2.0});
    series.row({0.5, 1.0 / 3.0, -1e-12});
    CHECK(read_text(path) == "time,h_I,\"h,II\"\n0,0.1,2\n0.5,0.3333333333,-1e-12\n");  // flushed per row
    CHECK_THROWS_WITH_AS(series.row({1.0, 2.0}), "csv row: expected 3 values, got 2", scc::ConfigError);
    CHECK_THROWS_AS(series.row({1.0, 2.0, 3.0, 4.0}), scc::ConfigError);
  }
  CHECK(read_text(path) == "time,h_I,\"h,II\"\n0,0.1,2\n0.5,0.3333333333,-1e-12\n");
}
