#include "scc/io/run_writer.hpp"

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <set>
#include <system_error>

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

struct RunWriter::Impl {
  std::string path;
  std::string xmf_path;
  std::string h5_name;  // file name only: the XDMF refers to the HDF5 file relative to itself
  std::string case_name;
  h5::Handle file;  // declared first so it is closed last
  h5::Handle meta;
  h5::Handle parameters;
  h5::Handle frames_group;
  std::vector<xdmf::FrameRecord> frames;
  bool closed = false;

  void require_open() const {
    if (closed) throw IoError("run writer: file already closed", path);
  }
  void write_xdmf() const { xdmf::write_atomically(xmf_path, xdmf::document(h5_name, case_name, frames)); }
  herr_t close_handles() {
    herr_t status = 0;
    for (h5::Handle* h : {&frames_group, &parameters, &meta, &file}) {
      if (h->reset() < 0) status = -1;
    }
    return status;
  }
};

RunWriter::RunWriter(const std::string& path, const std::string& case_name, int dim, double spacing)
    : impl_(std::make_unique<Impl>()) {
  if (dim != 2 && dim != 3) throw ConfigError(expected("dim", "2 or 3", dim));
  if (!(spacing > 0)) throw ConfigError(expected("spacing", "> 0", spacing));
  Impl& m = *impl_;
  m.path = path;
  const fs::path p(path);
  m.h5_name = p.filename().string();
  m.xmf_path = p.extension() == ".h5" ? fs::path(p).replace_extension(".xmf").string() : path + ".xmf";
  m.case_name = case_name;

  h5::silence_error_printing();
  create_parent_directories(path);

  h5::Handle fapl(h5::check_id(H5Pcreate(H5P_FILE_ACCESS), "cannot create property list", path), H5Pclose);
  // The 1.8 format: readable by any HDF5 since 1.8 (ParaView, h5py) and, unlike the 1.10 format,
  // no "file open for writing" flag that would block readers after a crash; dense attribute
  // storage lifts the 64 KiB limit on /meta/parameters.
  h5::check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "cannot set format", path);
  h5::check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "cannot set close degree", path);
  m.file = h5::Handle(h5::check_id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()),
                                   "cannot create file", path),
                      H5Fclose);

  m.meta = h5::create_group(m.file.get(), "meta", path);
  h5::write_attribute(m.meta.get(), "case", case_name, path);
  h5::write_attribute(m.meta.get(), "version", std::string(SCC_VERSION), path);
  h5::write_attribute(m.meta.get(), "dim", std::int64_t{dim}, path);
  h5::write_attribute(m.meta.get(), "spacing", spacing, path);
  h5::write_attribute(m.meta.get(), "created", iso_time_now(), path);
  h5::write_attribute(m.meta.get(), "wall_time_s", 0.0, path);  // 0 until close(): the run did not finish
  m.parameters = h5::create_group(m.meta.get(), "parameters", path);
  m.frames_group = h5::create_group(m.file.get(), "frames", path);
  h5::check(H5Fflush(m.file.get(), H5F_SCOPE_GLOBAL), "cannot flush file", path);
  m.write_xdmf();
}

RunWriter::~RunWriter() {
  if (impl_ && !impl_->closed) {
    impl_->closed = true;
    impl_->close_handles();  // errors ignored: a destructor must not throw
    H5Eclear2(H5E_DEFAULT);
  }
}

void RunWriter::set_attribute(const std::string& name, const std::string& value) {
  impl_->require_open();
  h5::write_attribute(impl_->meta.get(), name, value, impl_->path);
}

void RunWriter::set_attribute(const std::string& name, double value) {
  impl_->require_open();
  h5::write_attribute(impl_->meta.get(), name, value, impl_->path);
}

void RunWriter::set_parameter(const std::string& name, const std::string& value) {
  impl_->require_open();
  h5::write_attribute(impl_->parameters.get(), name, value, impl_->path);
}

void RunWriter::write_frame(const FrameView& frame) {
  Impl& m = *impl_;
  m.require_open();
  check_frame(frame);
  const std::string& path = m.path;
  const std::string name = frame_name(m.frames.size());
  const hsize_t n = frame.position.size();
  const hsize_t vec_dims[2] = {n, 3};
  const hsize_t scalar_dims[1] = {n};
  xdmf::FrameRecord record{"/frames/" + name, frame.time, static_cast<std::size_t>(n), {}};
  try {
    h5::Handle group = h5::create_group(m.frames_group.get(), name, path);
    h5::write_attribute(group.get(), "time", frame.time, path);
    h5::write_attribute(group.get(), "step", std::int64_t{frame.step}, path);
    const double* pos = n ? frame.position.data()->data() : nullptr;
    const double* vel = n ? frame.velocity.data()->data() : nullptr;
    h5::write_dataset(group.get(), "position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, vec_dims, pos, path);
    h5::write_dataset(group.get(), "velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, vec_dims, vel, path);
    h5::write_dataset(group.get(), "pressure", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, scalar_dims,
                      frame.pressure.data(), path);
    h5::write_dataset(group.get(), "kind", H5T_STD_I8LE, H5T_NATIVE_INT8, scalar_dims, frame.kind.data(), path);
    for (const ScalarField& field : frame.extra) {
      h5::write_dataset(group.get(), field.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, scalar_dims, field.data.data(),
                        path);
      record.extra.push_back(field.name);
    }
    h5::check(group.reset(), "cannot close group " + name, path);
  } catch (...) {
    // Drop the half-written frame so the file holds only whole frames and the next one can reuse the name.
    H5Ldelete(m.frames_group.get(), name.c_str(), H5P_DEFAULT);
    H5Eclear2(H5E_DEFAULT);
    throw;
  }
  h5::check(H5Fflush(m.file.get(), H5F_SCOPE_GLOBAL), "cannot flush file", path);
  m.frames.push_back(std::move(record));
  m.write_xdmf();
}

void RunWriter::close(double wall_time_s) {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;  // even if closing fails below, the handles are released and later calls are no-ops
  try {
    h5::write_attribute(m.meta.get(), "wall_time_s", wall_time_s, m.path);
    h5::check(H5Fflush(m.file.get(), H5F_SCOPE_GLOBAL), "cannot flush file", m.path);
  } catch (...) {
    m.close_handles();
    throw;
  }
  h5::check(m.close_handles(), "cannot close file", m.path);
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
