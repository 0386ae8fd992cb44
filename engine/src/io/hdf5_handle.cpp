#include "io/hdf5_handle.hpp"

#include <algorithm>

#include "scc/core/error.hpp"

namespace scc::io::h5 {

namespace {

// Rows per chunk: 16384 rows of 3 doubles is 384 KiB, inside HDF5's default 1 MiB chunk cache.
// Frames are written whole and never extended, so the chunk size only matters for partial reads.
constexpr hsize_t kChunkRows = 16384;

// gzip level (with the shuffle filter) for datasets; 0 stores raw chunks. Measured with 10 frames of
// 200k particles (lattice plus noise, one extra field): raw 139 MB in 0.1 s, level 1 104 MB in 2.5 s.
// A quarter of the disk is not worth 25x the write time and slower frame scrubbing in ParaView.
constexpr unsigned kDeflateLevel = 0;

herr_t collect_innermost(unsigned n, const H5E_error2_t* err, void* client) {
  // Walking upward, entry 0 is the innermost (most specific) error.
  if (n == 0 && err && err->desc) *static_cast<std::string*>(client) = err->desc;
  return 0;
}

}  // namespace

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    reset();
    id_ = other.id_;
    closer_ = other.closer_;
    other.id_ = -1;
  }
  return *this;
}

herr_t Handle::reset() {
  herr_t status = 0;
  if (id_ >= 0 && closer_) status = closer_(id_);
  id_ = -1;
  return status;
}

void silence_error_printing() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

std::string take_error_detail() {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_innermost, &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail;
}

void fail(const std::string& what, const std::string& path) {
  std::string detail = take_error_detail();
  std::string message = "hdf5: " + what;
  if (!detail.empty()) message += " (" + detail + ")";
  throw IoError(message, path);
}

Handle create_group(hid_t parent, const std::string& name, const std::string& path) {
  hid_t id = H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  return Handle(check_id(id, "cannot create group " + name, path), H5Gclose);
}

namespace {

void remove_existing_attribute(hid_t obj, const std::string& name, const std::string& path) {
  htri_t exists = H5Aexists(obj, name.c_str());
  check(exists < 0 ? -1 : 0, "cannot query attribute " + name, path);
  if (exists > 0) check(H5Adelete(obj, name.c_str()), "cannot replace attribute " + name, path);
}

void write_scalar_attribute(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type,
                            const void* value, const std::string& path) {
  remove_existing_attribute(obj, name, path);
  Handle space(check_id(H5Screate(H5S_SCALAR), "cannot create dataspace", path), H5Sclose);
  hid_t id = H5Acreate2(obj, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT);
  Handle attr(check_id(id, "cannot create attribute " + name, path), H5Aclose);
  check(H5Awrite(attr.get(), mem_type, value), "cannot write attribute " + name, path);
  check(attr.reset(), "cannot close attribute " + name, path);
}

}  // namespace

void write_attribute(hid_t obj, const std::string& name, const std::string& value, const std::string& path) {
  // Variable-length UTF-8: h5py reads it as str, h5dump prints it as text.
  Handle type(check_id(H5Tcopy(H5T_C_S1), "cannot create string type", path), H5Tclose);
  check(H5Tset_size(type.get(), H5T_VARIABLE), "cannot size string type", path);
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot set string charset", path);
  const char* text = value.c_str();
  write_scalar_attribute(obj, name, type.get(), type.get(), &text, path);
}

void write_attribute(hid_t obj, const std::string& name, double value, const std::string& path) {
  write_scalar_attribute(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, path);
}

void write_attribute(hid_t obj, const std::string& name, std::int64_t value, const std::string& path) {
  write_scalar_attribute(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, path);
}

void write_dataset(hid_t group, const std::string& name, hid_t file_type, hid_t mem_type,
                   std::span<const hsize_t> dims, const void* data, const std::string& path) {
  const int rank = static_cast<int>(dims.size());
  Handle space(check_id(H5Screate_simple(rank, dims.data(), nullptr), "cannot create dataspace for " + name, path),
               H5Sclose);
  Handle dcpl(check_id(H5Pcreate(H5P_DATASET_CREATE), "cannot create property list", path), H5Pclose);
  const bool empty = dims[0] == 0;
  if (!empty) {  // a chunk may not exceed a fixed dimension, so an empty dataset stays contiguous
    hsize_t chunk[2] = {std::min(dims[0], kChunkRows), rank > 1 ? dims[1] : 1};
    check(H5Pset_chunk(dcpl.get(), rank, chunk), "cannot set chunking for " + name, path);
    if constexpr (kDeflateLevel > 0) {
      check(H5Pset_shuffle(dcpl.get()), "cannot set shuffle for " + name, path);
      check(H5Pset_deflate(dcpl.get(), kDeflateLevel), "cannot set gzip for " + name, path);
    }
  }
  hid_t id = H5Dcreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT);
  Handle dset(check_id(id, "cannot create dataset " + name, path), H5Dclose);
  if (!empty) {
    check(H5Dwrite(dset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "cannot write dataset " + name,
          path);
  }
  check(dset.reset(), "cannot close dataset " + name, path);
}

}  // namespace scc::io::h5

namespace scc::io::h5 {

Handle open_group(hid_t parent, const std::string& name, const std::string& path) {
  return Handle(check_id(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "cannot open group " + name, path), H5Gclose);
}

bool has_attribute(hid_t obj, const std::string& name) {
  const htri_t e = H5Aexists(obj, name.c_str());
  H5Eclear2(H5E_DEFAULT);
  return e > 0;
}

bool has_link(hid_t parent, const std::string& name) {
  const htri_t e = H5Lexists(parent, name.c_str(), H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  return e > 0;
}

namespace {
void read_scalar_attribute(hid_t obj, const std::string& name, hid_t mem_type, void* value, const std::string& path) {
  Handle attr(check_id(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "cannot open attribute " + name, path), H5Aclose);
  check(H5Aread(attr.get(), mem_type, value), "cannot read attribute " + name, path);
}
}  // namespace

double read_double_attribute(hid_t obj, const std::string& name, const std::string& path) {
  double v = 0;
  read_scalar_attribute(obj, name, H5T_NATIVE_DOUBLE, &v, path);
  return v;
}

std::int64_t read_int_attribute(hid_t obj, const std::string& name, const std::string& path) {
  std::int64_t v = 0;
  read_scalar_attribute(obj, name, H5T_NATIVE_INT64, &v, path);
  return v;
}

std::string read_string_attribute(hid_t obj, const std::string& name, const std::string& path) {
  Handle attr(check_id(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "cannot open attribute " + name, path), H5Aclose);
  Handle type(check_id(H5Tcopy(H5T_C_S1), "cannot make string type", path), H5Tclose);
  check(H5Tset_size(type.get(), H5T_VARIABLE), "cannot make string type", path);
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot make string type", path);
  char* text = nullptr;
  check(H5Aread(attr.get(), type.get(), &text), "cannot read attribute " + name, path);
  std::string out = text ? text : "";
  H5free_memory(text);
  return out;
}

std::vector<hsize_t> dataset_dims(hid_t group, const std::string& name, const std::string& path) {
  Handle dset(check_id(H5Dopen2(group, name.c_str(), H5P_DEFAULT), "cannot open dataset " + name, path), H5Dclose);
  Handle space(check_id(H5Dget_space(dset.get()), "cannot read the shape of " + name, path), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail("cannot read the shape of " + name, path);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

void read_dataset(hid_t group, const std::string& name, hid_t mem_type, std::size_t count, void* data,
                  const std::string& path) {
  const auto dims = dataset_dims(group, name, path);
  std::size_t n = 1;
  for (auto d : dims) n *= static_cast<std::size_t>(d);
  if (n != count)
    throw IoError("hdf5: dataset " + name + " holds " + std::to_string(n) + " values, expected " + std::to_string(count),
                  path);
  if (n == 0) return;
  Handle dset(check_id(H5Dopen2(group, name.c_str(), H5P_DEFAULT), "cannot open dataset " + name, path), H5Dclose);
  check(H5Dread(dset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "cannot read dataset " + name, path);
}

std::vector<std::string> link_names(hid_t group, const std::string& path) {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->push_back(name);
    return 0;
  };
  check(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names), "cannot list a group", path);
  return names;
}

}  // namespace scc::io::h5
