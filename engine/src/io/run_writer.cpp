#include "scc/io/run_writer.hpp"

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <set>
#include <system_error>
#include <variant>

#include <unistd.h>

#include "io/hdf5_handle.hpp"
#include "io/xdmf.hpp"
#include "scc/core/error.hpp"

#ifndef SCC_VERSION
#define SCC_VERSION "unknown"
#endif

namespace scc::io {

namespace fs = std::filesystem;

static_assert(sizeof(Vec3) == 3 * sizeof(double), "positions are written straight from the Vec3 array");

namespace {

void create_parent_directories(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw IoError("cannot create directory " + parent.string() + " (" + ec.message() + ")", path);
}

std::string iso_time_now() {
  std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

std::string frame_name(std::size_t index) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%05zu", index);
  return buf;
}

void check_count(const std::string& field, std::size_t expected_count, std::size_t got) {
  if (got != expected_count) {
    throw ConfigError(field + ": expected " + std::to_string(expected_count) + " values, got " +
                      std::to_string(got));
  }
}

// Extra fields become dataset names beside the fixed ones; a clash would overwrite or fail late.
void check_frame(const FrameView& frame) {
  const std::size_t n = frame.position.size();
  check_count("frame.velocity", n, frame.velocity.size());
  check_count("frame.pressure", n, frame.pressure.size());
  check_count("frame.kind", n, frame.kind.size());
  std::set<std::string> names = {"position", "velocity", "pressure", "kind"};
  for (const ScalarField& field : frame.extra) {
    if (field.name.empty() || field.name == "." || field.name.find('/') != std::string::npos) {
      throw ConfigError("frame.extra: expected a field name without '/', got '" + field.name + "'");
    }
    if (!names.insert(field.name).second) {
      throw ConfigError("frame.extra: expected a new field name, got '" + field.name + "' twice or a fixed name");
    }
    check_count("frame.extra." + field.name, n, field.data.size());
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// RunWriter
//
// Kill-safe by construction: no file is ever changed in place. Each frame is its own small HDF5
// file, <stem>.frames/NNNNN.h5, written under a temporary name and renamed when complete; the run
// file <stem>.h5 holds /meta and, in /frames, one external link per frame, and it is rewritten
// whole (temporary file, rename) after every frame and attribute change. A run killed at any
// moment leaves the last complete run file and every frame it lists. HDF5 follows the external
// links itself, so readers open "/frames/00003/position" in the run file as before.

namespace {

using Attribute = std::variant<std::string, double, std::int64_t>;
using Attributes = std::vector<std::pair<std::string, Attribute>>;

void set_in(Attributes& list, const std::string& name, Attribute v) {
  for (auto& [k, old] : list)
    if (k == name) { old = std::move(v); return; }
  list.emplace_back(name, std::move(v));
}

void write_all(hid_t obj, const Attributes& list, const std::string& path) {
  for (const auto& [k, v] : list) std::visit([&](const auto& x) { h5::write_attribute(obj, k, x, path); }, v);
}

// Every scalar attribute of an object (strings, floats, integers), in creation order where kept.
Attributes read_all(hid_t obj, const std::string& path) {
  struct Ctx { Attributes out; std::string path; } ctx{{}, path};
  auto one = [](hid_t loc, const char* name, const H5A_info_t*, void* data) -> herr_t {
    auto& c = *static_cast<Ctx*>(data);
    h5::Handle attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) return -1;
    h5::Handle type(H5Aget_type(attr.get()), H5Tclose);
    switch (H5Tget_class(type.get())) {
      case H5T_STRING: c.out.emplace_back(name, h5::read_string_attribute(loc, name, c.path)); break;
      case H5T_FLOAT: c.out.emplace_back(name, h5::read_double_attribute(loc, name, c.path)); break;
      case H5T_INTEGER: c.out.emplace_back(name, h5::read_int_attribute(loc, name, c.path)); break;
      default: break;
    }
    return 0;
  };
  h5::check(H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, nullptr, one, &ctx), "cannot read attributes", path);
  return ctx.out;
}

h5::Handle file_access(const std::string& path) {
  h5::Handle fapl(h5::check_id(H5Pcreate(H5P_FILE_ACCESS), "cannot create property list", path), H5Pclose);
  // The 1.8 format: readable by any HDF5 since 1.8 (ParaView, h5py) and, unlike the 1.10 format,
  // no "file open for writing" flag; dense attribute storage lifts the 64 KiB limit on
  // /meta/parameters.
  h5::check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "cannot set format", path);
  h5::check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "cannot set close degree", path);
  return fapl;
}

void rename_over(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw IoError("cannot rename " + tmp + " (" + ec.message() + ")", path);
}

bool is_frame_file(const fs::path& f) {
  const std::string n = f.filename().string();
  if (n.size() < 8 || n.compare(5, 3, ".h5") != 0) return false;
  for (int k = 0; k < 5; ++k)
    if (n[k] < '0' || n[k] > '9') return false;
  return true;
}

}  // namespace

struct RunWriter::Impl {
  std::string path;
  std::string xmf_path;
  std::string h5_name;     // file name only: the XDMF refers to the HDF5 file relative to itself
  std::string frames_dir;  // <stem>.frames beside the run file
  std::string frames_rel;  // its name relative to the run file's directory
  std::string case_name;
  Attributes meta, parameters;
  std::vector<StageRecord> stages;
  std::vector<xdmf::FrameRecord> frames;
  bool closed = false;

  void require_open() const {
    if (closed) throw IoError("run writer: file already closed", path);
  }
  void write_xdmf() const { xdmf::write_atomically(xmf_path, xdmf::document(h5_name, case_name, frames)); }
  std::string frame_file(std::size_t k) const { return frames_dir + "/" + frame_name(k) + ".h5"; }
  void set_paths(const std::string& p_) {
    path = p_;
    const fs::path p(path);
    h5_name = p.filename().string();
    xmf_path = p.extension() == ".h5" ? fs::path(p).replace_extension(".xmf").string() : path + ".xmf";
    frames_rel = (p.extension() == ".h5" ? p.stem().string() : h5_name) + ".frames";
    frames_dir = (p.parent_path() / frames_rel).string();
  }
  // The run file, whole: /meta, /meta/parameters, /frames with one external link per frame.
  void write_index() const {
    const std::string tmp = path + ".tmp" + std::to_string(::getpid());
    try {
      h5::Handle fapl = file_access(tmp);
      h5::Handle file(h5::check_id(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "cannot create file", path),
                      H5Fclose);
      h5::Handle m = h5::create_group(file.get(), "meta", path);
      write_all(m.get(), meta, path);
      h5::Handle pg = h5::create_group(m.get(), "parameters", path);
      write_all(pg.get(), parameters, path);
      if (!stages.empty()) {
        h5::Handle sg = h5::create_group(m.get(), "stages", path);
        for (std::size_t k = 0; k < stages.size(); ++k) {
          h5::Handle g = h5::create_group(sg.get(), frame_name(k), path);
          h5::write_attribute(g.get(), "name", stages[k].name, path);
          h5::write_attribute(g.get(), "t_start", stages[k].t_start, path);
          h5::write_attribute(g.get(), "t_end", stages[k].t_end, path);
          h5::write_attribute(g.get(), "first_frame", std::int64_t{stages[k].first_frame}, path);
          h5::write_attribute(g.get(), "frames", std::int64_t{stages[k].frames}, path);
        }
      }
      h5::Handle fg = h5::create_group(file.get(), "frames", path);
      for (std::size_t k = 0; k < frames.size(); ++k) {
        const std::string target = frames_rel + "/" + frame_name(k) + ".h5";
        h5::check(H5Lcreate_external(target.c_str(), "/", fg.get(), frame_name(k).c_str(), H5P_DEFAULT, H5P_DEFAULT),
                  "cannot link frame " + frame_name(k), path);
      }
      h5::check(fg.reset(), "cannot close group frames", path);
      h5::check(pg.reset(), "cannot close group parameters", path);
      h5::check(m.reset(), "cannot close group meta", path);
      h5::check(file.reset(), "cannot close file", path);
    } catch (...) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw;
    }
    rename_over(tmp, path);
  }
  // Frame files numbered `from` and above (a previous run's, or written after a checkpoint).
  void remove_frame_files(std::size_t from) const {
    std::error_code ec;
    if (!fs::is_directory(frames_dir, ec)) return;
    for (const auto& e : fs::directory_iterator(frames_dir, ec))
      if (is_frame_file(e.path()) && std::stoul(e.path().filename().string().substr(0, 5)) >= from) fs::remove(e.path(), ec);
  }
};

RunWriter::RunWriter(const std::string& path, const std::string& case_name, int dim, double spacing)
    : impl_(std::make_unique<Impl>()) {
  if (dim != 2 && dim != 3) throw ConfigError(expected("dim", "2 or 3", dim));
  if (!(spacing > 0)) throw ConfigError(expected("spacing", "> 0", spacing));
  Impl& m = *impl_;
  m.set_paths(path);
  m.case_name = case_name;
  h5::silence_error_printing();
  create_parent_directories(path);
  m.remove_frame_files(0);
  std::error_code ec;
  fs::create_directories(m.frames_dir, ec);
  if (ec) throw IoError("cannot create directory " + m.frames_dir + " (" + ec.message() + ")", path);
  set_in(m.meta, "case", case_name);
  set_in(m.meta, "version", std::string(SCC_VERSION));
  set_in(m.meta, "dim", std::int64_t{dim});
  set_in(m.meta, "spacing", spacing);
  set_in(m.meta, "created", iso_time_now());
  set_in(m.meta, "wall_time_s", 0.0);  // 0 until close(): the run did not finish
  set_in(m.meta, "frames_directory", m.frames_rel);
  m.write_index();
  m.write_xdmf();
}

RunWriter::RunWriter(const std::string& path, Continue c) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.set_paths(path);
  h5::silence_error_printing();
  if (!fs::exists(path)) throw IoError("restart: the run's output file is missing", path);
  {
    h5::Handle fapl = file_access(path);
    h5::Handle file(h5::check_id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), "cannot open file", path), H5Fclose);
    h5::Handle meta = h5::open_group(file.get(), "meta", path);
    m.meta = read_all(meta.get(), path);
    h5::Handle pg = h5::open_group(meta.get(), "parameters", path);
    m.parameters = read_all(pg.get(), path);
    if (h5::has_link(meta.get(), "stages")) {
      h5::Handle sg = h5::open_group(meta.get(), "stages", path);
      for (const auto& name : h5::link_names(sg.get(), path)) {
        h5::Handle g = h5::open_group(sg.get(), name, path);
        StageRecord r;
        r.name = h5::read_string_attribute(g.get(), "name", path);
        r.t_start = h5::read_double_attribute(g.get(), "t_start", path);
        r.t_end = h5::read_double_attribute(g.get(), "t_end", path);
        r.first_frame = static_cast<int>(h5::read_int_attribute(g.get(), "first_frame", path));
        r.frames = static_cast<int>(h5::read_int_attribute(g.get(), "frames", path));
        m.stages.push_back(std::move(r));
      }
    }
    m.case_name = h5::read_string_attribute(meta.get(), "case", path);
  }
  static const std::set<std::string> fixed = {"position", "velocity", "pressure", "kind"};
  for (int k = 0; k < c.keep_frames; ++k) {
    const std::string ff = m.frame_file(static_cast<std::size_t>(k));
    if (!fs::exists(ff))
      throw IoError("restart: the run's output holds " + std::to_string(k) + " frames, the checkpoint " +
                        std::to_string(c.keep_frames),
                    path);
    h5::Handle file(h5::check_id(H5Fopen(ff.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "cannot open frame", ff), H5Fclose);
    xdmf::FrameRecord r{"/frames/" + frame_name(static_cast<std::size_t>(k)), h5::read_double_attribute(file.get(), "time", ff), 0,
                        {}};
    r.count = static_cast<std::size_t>(h5::dataset_dims(file.get(), "pressure", ff).at(0));
    for (const auto& d : h5::link_names(file.get(), ff))
      if (!fixed.count(d)) r.extra.push_back(d);
    m.frames.push_back(std::move(r));
  }
  m.remove_frame_files(static_cast<std::size_t>(c.keep_frames));  // written after the checkpoint
  set_in(m.meta, "wall_time_s", 0.0);
  m.write_index();
  m.write_xdmf();
}

RunWriter::~RunWriter() = default;

void RunWriter::set_attribute(const std::string& name, const std::string& value) {
  impl_->require_open();
  set_in(impl_->meta, name, value);
  impl_->write_index();
}

void RunWriter::set_attribute(const std::string& name, double value) {
  impl_->require_open();
  set_in(impl_->meta, name, value);
  impl_->write_index();
}

void RunWriter::set_parameter(const std::string& name, const std::string& value) {
  impl_->require_open();
  set_in(impl_->parameters, name, value);
  impl_->write_index();
}

void RunWriter::set_stages(const std::vector<StageRecord>& stages) {
  impl_->require_open();
  impl_->stages = stages;
  impl_->write_index();
}

void RunWriter::write_frame(const FrameView& frame) {
  Impl& m = *impl_;
  m.require_open();
  check_frame(frame);
  const std::string name = frame_name(m.frames.size());
  const std::string path = m.frame_file(m.frames.size());
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  const hsize_t n = frame.position.size();
  const hsize_t vec_dims[2] = {n, 3};
  const hsize_t scalar_dims[1] = {n};
  xdmf::FrameRecord record{"/frames/" + name, frame.time, static_cast<std::size_t>(n), {}};
  try {
    h5::Handle fapl = file_access(tmp);
    h5::Handle file(h5::check_id(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "cannot create file", path),
                    H5Fclose);
    const hid_t g = file.get();
    h5::write_attribute(g, "time", frame.time, path);
    h5::write_attribute(g, "step", std::int64_t{frame.step}, path);
    const double* pos = n ? frame.position.data()->data() : nullptr;
    const double* vel = n ? frame.velocity.data()->data() : nullptr;
    h5::write_dataset(g, "position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, vec_dims, pos, path);
    h5::write_dataset(g, "velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, vec_dims, vel, path);
    h5::write_dataset(g, "pressure", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, scalar_dims, frame.pressure.data(), path);
    h5::write_dataset(g, "kind", H5T_STD_I8LE, H5T_NATIVE_INT8, scalar_dims, frame.kind.data(), path);
    for (const ScalarField& field : frame.extra) {
      h5::write_dataset(g, field.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, scalar_dims, field.data.data(), path);
      record.extra.push_back(field.name);
    }
    h5::check(file.reset(), "cannot close file", path);
    rename_over(tmp, path);
  } catch (...) {
    // Nothing half-written stays: the run file lists only whole frames.
    std::error_code ec;
    fs::remove(tmp, ec);
    H5Eclear2(H5E_DEFAULT);
    throw;
  }
  m.frames.push_back(std::move(record));
  try {
    m.write_index();
  } catch (...) {
    m.frames.pop_back();
    throw;
  }
  m.write_xdmf();
}

void RunWriter::close(double wall_time_s) {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;  // later calls are no-ops
  set_in(m.meta, "wall_time_s", wall_time_s);
  m.write_index();
  m.write_xdmf();
}

int RunWriter::frames() const { return static_cast<int>(impl_->frames.size()); }

const std::string& RunWriter::path() const { return impl_->path; }

std::string RunWriter::xdmf_path() const { return impl_->xmf_path; }

// ---------------------------------------------------------------------------------------------
// CsvSeries

struct CsvSeries::Impl {
  std::string path;
  std::FILE* file = nullptr;
  std::size_t columns = 0;
  ~Impl() {
    if (file) std::fclose(file);
  }
};

namespace {

// RFC 4180 quoting for a header cell that would otherwise break the row.
std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

CsvSeries::CsvSeries(const std::string& path, const std::vector<std::string>& columns)
    : impl_(std::make_unique<Impl>()) {
  if (columns.empty()) throw ConfigError("csv columns: expected at least one column, got 0");
  impl_->path = path;
  impl_->columns = columns.size();
  create_parent_directories(path);
  impl_->file = std::fopen(path.c_str(), "w");
  if (!impl_->file) throw IoError("cannot create csv file", path);
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) header += ',';
    header += csv_cell(columns[i]);
  }
  header += '\n';
  if (std::fputs(header.c_str(), impl_->file) < 0 || std::fflush(impl_->file) != 0) {
    throw IoError("cannot write csv file", path);
  }
}

CsvSeries::~CsvSeries() = default;

void CsvSeries::row(const std::vector<double>& values) {
  if (values.size() != impl_->columns) {
    throw ConfigError("csv row: expected " + std::to_string(impl_->columns) + " values, got " +
                      std::to_string(values.size()));
  }
  std::string line;
  char buf[32];
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.10g", values[i]);
    if (i) line += ',';
    line += buf;
  }
  line += '\n';
  if (std::fputs(line.c_str(), impl_->file) < 0 || std::fflush(impl_->file) != 0) {
    throw IoError("cannot write csv file", impl_->path);
  }
}

const std::string& CsvSeries::path() const { return impl_->path; }

}  // namespace scc::io
