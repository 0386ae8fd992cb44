#pragma once
// The small family of exceptions the core throws. Bindings turn them into Lua errors that carry
// the script's line; the CLI prints them and exits non-zero.
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace scc {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Bad user input: names the field, the value and what was expected.
struct ConfigError : Error {
  using Error::Error;
};

// A linear solve that did not converge.
struct SolverError : Error {
  SolverError(const std::string& what, int iterations, double residual)
      : Error(what), iterations(iterations), residual(residual) {}
  int iterations;
  double residual;
};

// A NaN, an exploding velocity, a particle that left the domain.
struct NumericalError : Error {
  using Error::Error;
};

// A file that cannot be read or written.
struct IoError : Error {
  IoError(const std::string& what, std::string path) : Error(what + ": " + path), path(std::move(path)) {}
  std::string path;
};

// "material.viscosity: expected > 0, got -1"
std::string expected(const std::string& field, const std::string& expectation, double got);

// Numbers and vectors in messages: "%.6g" and "(x, y, z)" with "%.4g".
std::string format_number(double v);
std::string format_vec(const Eigen::Vector3d& v);

}  // namespace scc

#ifndef NDEBUG
#include <cassert>
#define SCC_ASSERT(cond) assert(cond)
#else
#define SCC_ASSERT(cond) ((void)0)
#endif
