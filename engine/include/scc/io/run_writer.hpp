#pragma once
// One HDF5 file per run, with an XDMF file beside it so ParaView opens the run directly.
//
// Layout of the HDF5 file:
//   /meta (group) attributes: case (string), version (string), dim (int), spacing (double),
//                             created (string, ISO time), wall_time_s (double, updated at close),
//                             plus any string/double attribute given with set_attribute()
//   /meta/parameters (group) one string attribute per parameter (name = value as given)
//   /frames/NNNNN (group) attributes time (double), step (int); datasets
//        position (N x 3 double), velocity (N x 3 double), pressure (N double), kind (N int8)
//        and every extra scalar field given in the frame (N double)
// After each frame the HDF5 file is flushed and the XDMF file is rewritten whole, so a run that
// stops (crash, error, Ctrl-C) leaves every frame written so far readable.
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

class RunWriter {
 public:
  // Creates (truncates) `path` (.h5) and `path` with .xmf. Throws IoError naming the path.
  RunWriter(const std::string& path, const std::string& case_name, int dim, double spacing);
  ~RunWriter();  // closes; never throws
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  void set_attribute(const std::string& name, const std::string& value);
  void set_attribute(const std::string& name, double value);
  void set_parameter(const std::string& name, const std::string& value);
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
