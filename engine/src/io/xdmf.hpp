#pragma once
// The XDMF 3 description of a run's HDF5 file: a temporal collection with one Polyvertex grid per
// frame. Internal to the engine; RunWriter rewrites the whole document after every frame.
#include <cstddef>
#include <string>
#include <vector>

namespace scc::io::xdmf {

// What the document needs to know about one frame already in the HDF5 file.
struct FrameRecord {
  std::string group;               // "/frames/00000"
  double time = 0;                 // s
  std::size_t count = 0;           // particles in this frame
  std::vector<std::string> extra;  // extra scalar datasets, in the order written
};

// The complete XML text. `h5_name` is the HDF5 file name as seen from the XDMF file's directory.
// Frames without particles are left out (the readers reject zero-sized arrays).
std::string document(const std::string& h5_name, const std::string& run_name,
                     const std::vector<FrameRecord>& frames);

// Writes `text` to `path` through a temporary file and a rename, so readers never see half a file.
// Throws IoError naming the path.
void write_atomically(const std::string& path, const std::string& text);

}  // namespace scc::io::xdmf
