#pragma once
// One HDF5 run file per run, its frames beside it, and an XDMF file so ParaView opens the run.
//
// Layout:
//   <stem>.h5  the run file:
//     /meta (group) attributes: case (string), version (string), dim (int), spacing (double),
//                   created (string, ISO time), wall_time_s (double, set at close; 0 while running),
//                   frames_directory (string), plus any attribute given with set_attribute()
//     /meta/parameters (group) one string attribute per parameter (name = value as given)
//     /meta/stages/NNNNN (groups, a staged sequence) attributes name (string), t_start, t_end (s),
//                   first_frame, frames (int): the runs that wrote this file, in order
//     /frames/NNNNN  an external link to the root group of <stem>.frames/NNNNN.h5
//   <stem>.frames/NNNNN.h5  one frame: attributes time (double), step (int); datasets
//        position (N x 3 double), velocity (N x 3 double), pressure (N double), kind (N int8)
//        and every extra scalar field given in the frame (N double)
// HDF5 follows the links itself: "/frames/00003/position" opens in the run file as if the frame
// were inside it (h5py, ParaView through the XDMF file, h5dump with --follow-links... all do).
// Kill-safe: no file is changed in place. A frame file is written under a temporary name and
// renamed when whole; the run file is rewritten whole (temporary name, rename) after every frame
// and attribute. A run killed at any moment (SIGKILL included) leaves a run file that opens and
// lists only complete frames.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "scc/core/types.hpp"

namespace scc::io {

struct ScalarField {
  std::string name;              // dataset name, e.g. "viscosity"
  std::span<const double> data;  // one value per particle
};

struct FrameView {
  double time = 0;  // s
  long step = 0;
  std::span<const Vec3> position;
  std::span<const Vec3> velocity;
  std::span<const double> pressure;
  std::span<const std::int8_t> kind;
  std::vector<ScalarField> extra;
};

// One run of a staged sequence written into this file (RunDef::append).
struct StageRecord {
  std::string name;
  double t_start = 0, t_end = 0;  // s, simulated (t_end = t_start while the stage runs)
  int first_frame = 0;            // index of the stage's first frame in the file
  int frames = 0;                 // frames the stage wrote
};

class RunWriter {
 public:
  // Creates (truncates) `path` (.h5) and `path` with .xmf. Throws IoError naming the path.
  RunWriter(const std::string& path, const std::string& case_name, int dim, double spacing);
  // Continues the file a run wrote before it was stopped (restart from a checkpoint): keeps its
  // first `keep_frames` frames, drops any later ones, and writes on from there. Throws IoError if
  // the file is missing or holds fewer frames.
  struct Continue { int keep_frames; };
  RunWriter(const std::string& path, Continue c);
  ~RunWriter();  // closes; never throws
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  void set_attribute(const std::string& name, const std::string& value);
  void set_attribute(const std::string& name, double value);
  void set_parameter(const std::string& name, const std::string& value);
  // The stages of the sequence the file holds (all of them, replacing those set before).
  void set_stages(const std::vector<StageRecord>& stages);
  void write_frame(const FrameView& frame);
  void close(double wall_time_s);  // writes wall time, final flush; idempotent

  int frames() const;
  const std::string& path() const;
  std::string xdmf_path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Probe series as CSV: a header line then one row per call; flushed every row.
class CsvSeries {
 public:
  CsvSeries(const std::string& path, const std::vector<std::string>& columns);  // throws IoError
  ~CsvSeries();
  CsvSeries(const CsvSeries&) = delete;
  CsvSeries& operator=(const CsvSeries&) = delete;
  void row(const std::vector<double>& values);  // throws ConfigError on a wrong column count
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace scc::io
