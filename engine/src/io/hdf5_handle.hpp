#pragma once
// Small layer over the HDF5 C API used by RunWriter: an owning identifier, return-code checks that
// throw scc::IoError with the file path and HDF5's own innermost message, and attribute/dataset
// helpers. Internal to the engine (not a public header).
#include <hdf5.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace scc::io::h5 {

// Owns one HDF5 identifier and releases it with the matching H5?close function.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = -1; }
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  herr_t reset();  // closes now; returns the close status (0 when nothing was open)

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

// Turns off HDF5's printing of its error stack to stderr (failures surface as exceptions instead).
void silence_error_printing();

// Innermost description on HDF5's error stack (the most specific one), then clears the stack.
std::string take_error_detail();

// Throws IoError("hdf5: <what> (<detail>)", path) if status/identifier is negative.
[[noreturn]] void fail(const std::string& what, const std::string& path);
inline hid_t check_id(hid_t id, const std::string& what, const std::string& path) {
  if (id < 0) fail(what, path);
  return id;
}
inline void check(herr_t status, const std::string& what, const std::string& path) {
  if (status < 0) fail(what, path);
}

Handle create_group(hid_t parent, const std::string& name, const std::string& path);

// Scalar attributes; an existing attribute of the same name is replaced.
void write_attribute(hid_t obj, const std::string& name, const std::string& value, const std::string& path);
void write_attribute(hid_t obj, const std::string& name, double value, const std::string& path);
void write_attribute(hid_t obj, const std::string& name, std::int64_t value, const std::string& path);

// A dataset of rank dims.size() (1 or 2), chunked along the first dimension, written whole.
// `file_type` is the stored type (e.g. H5T_IEEE_F64LE), `mem_type` the type of `data`.
void write_dataset(hid_t group, const std::string& name, hid_t file_type, hid_t mem_type,
                   std::span<const hsize_t> dims, const void* data, const std::string& path);

// Reading (checkpoints, a run writer that continues a file).
Handle open_group(hid_t parent, const std::string& name, const std::string& path);
bool has_link(hid_t parent, const std::string& name);
bool has_attribute(hid_t obj, const std::string& name);
double read_double_attribute(hid_t obj, const std::string& name, const std::string& path);
std::int64_t read_int_attribute(hid_t obj, const std::string& name, const std::string& path);
std::string read_string_attribute(hid_t obj, const std::string& name, const std::string& path);
std::vector<hsize_t> dataset_dims(hid_t group, const std::string& name, const std::string& path);
// Reads a whole dataset of `count` values (throws IoError if it holds another number).
void read_dataset(hid_t group, const std::string& name, hid_t mem_type, std::size_t count, void* data,
                  const std::string& path);
std::vector<std::string> link_names(hid_t group, const std::string& path);  // sorted by name

}  // namespace scc::io::h5
