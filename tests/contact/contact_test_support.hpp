#pragma once
// Shared fixtures of the contact tests: sampled training shapes and small helpers.

#include "tipforge/contact/contacts.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/geometry/sampling.hpp"
#include "tipforge/geometry/shapes.hpp"

#include <string>
#include <utility>
#include <vector>

namespace tipforge::testing {

/// A LoadedObject from a mesh: sampled at `spacing_mm` with a fixed seed, no grasps.
inline LoadedObject sampled_object(const std::string& name, TriangleMesh mesh, double spacing_mm = 0.5,
                                   std::uint64_t seed = 7) {
  LoadedObject object;
  object.spec.name = name;
  object.mesh = std::move(mesh);
  SamplingOptions sampling;
  sampling.spacing_mm = spacing_mm;
  sampling.seed = seed;
  object.cloud = sample_surface(object.mesh, sampling);
  return object;
}

/// An explicit grasp spec (mm when the object's scale is 1).
inline GraspSpec grasp_spec(const Eigen::Vector3d& c1, const Eigen::Vector3d& c2, const Eigen::Vector3d& t,
                            const std::string& label = "") {
  GraspSpec spec;
  spec.c1 = c1;
  spec.c2 = c2;
  spec.t = t;
  spec.label = label;
  return spec;
}

/// Collects log messages at warning level and above while alive.
class LogCapture {
 public:
  LogCapture() {
    set_log_sink([this](LogLevel level, const std::string& message) {
      if (level >= LogLevel::warning) warnings.push_back(message);
    });
  }
  ~LogCapture() { set_log_sink({}); }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  std::vector<std::string> warnings;  ///< captured warning and error messages
};

}  // namespace tipforge::testing
