#include "scc/io/frame_reader.hpp"

#include <filesystem>

#include "io/hdf5_handle.hpp"
#include "scc/core/error.hpp"

namespace scc::io {

const FrameField* FrameData::find(const std::string& name) const {
  for (const FrameField& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

FrameData read_frame(const std::string& path) {
  h5::silence_error_printing();
  if (!std::filesystem::exists(path)) throw IoError("no such file", path);
  h5::Handle file(h5::check_id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "cannot open frame", path), H5Fclose);
  const hid_t root = file.get();
  if (!h5::has_attribute(root, "time") || !h5::has_attribute(root, "step") || !h5::has_link(root, "position"))
    throw IoError("not an sccflow frame (expected the attributes time and step and a position dataset)",
                  path);
  FrameData out;
  out.time = h5::read_double_attribute(root, "time", path);
  out.step = static_cast<long>(h5::read_int_attribute(root, "step", path));
  out.count = static_cast<std::size_t>(h5::dataset_dims(root, "position", path).at(0));
  for (const std::string& name : h5::link_names(root, path)) {
    const auto dims = h5::dataset_dims(root, name, path);
    FrameField f;
    f.name = name;
    f.components = dims.size() == 2 ? static_cast<int>(dims[1]) : 1;
    if (dims.empty() || dims.size() > 2 || static_cast<std::size_t>(dims[0]) != out.count)
      throw IoError("dataset " + name + " does not hold one value or vector per particle (" +
                        std::to_string(out.count) + " particles)",
                    path);
    f.data.resize(out.count * static_cast<std::size_t>(f.components));
    h5::read_dataset(root, name, H5T_NATIVE_DOUBLE, f.data.size(), f.data.data(), path);  // HDF5 converts int8
    out.fields.push_back(std::move(f));
  }
  return out;
}

}  // namespace scc::io
