#pragma once
// Reading back one frame file that RunWriter wrote (<run>.frames/NNNNN.h5): its time, step and
// every per-particle dataset, for post-processing (scc.read_frame in Lua). A frame holds every
// particle (fluid, wall, dummy; the "kind" field tells them apart), in the order of the run.
#include <cstddef>
#include <string>
#include <vector>

namespace scc::io {

struct FrameField {
  std::string name;         // dataset name, e.g. "velocity"
  int components = 1;       // 1 (scalar) or 3 (position, velocity)
  std::vector<double> data; // count * components values, particle-major (x1 y1 z1 x2 ...)
};

struct FrameData {
  double time = 0;    // s
  long step = 0;
  std::size_t count = 0;  // particles
  std::vector<FrameField> fields;  // sorted by name
  // The field of that name, or nullptr.
  const FrameField* find(const std::string& name) const;
};

// Reads the whole frame. Throws IoError naming the path if the file is missing, is not a frame
// (no "time" or "step" attribute, no "position" dataset) or its datasets disagree in length.
FrameData read_frame(const std::string& path);

}  // namespace scc::io
