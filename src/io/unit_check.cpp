// unit_size_warning: a mesh whose size is implausible for an object a gripper holds, with the unit
// that would make it plausible (a YCB object, in metres, read as mm is 0.19 mm long).

#include "tipforge/io/mesh_io.hpp"

#include "tipforge/core/format.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <utility>
#include <vector>

namespace tipforge {
namespace {

std::string mm_text(double value) {
  return format_number(value, 3) + " mm";
}

}  // namespace

std::string unit_size_warning(const TriangleMesh& mesh_mm, double scale_to_mm, const std::string& unit_field) {
  if (mesh_mm.vertices.empty() || !(scale_to_mm > 0)) return {};
  const Eigen::AlignedBox3d box = bounding_box(mesh_mm);
  const double extent = box.sizes().maxCoeff();
  if (!std::isfinite(extent) || (extent >= plausible_object_min_mm && extent <= plausible_object_max_mm)) return {};
  const double in_file_units = extent / scale_to_mm;
  // Of the usual units, the one giving the size closest (by ratio) to a hand-sized 100 mm.
  const std::vector<std::pair<const char*, double>> units = {{"m", 1000.0}, {"cm", 10.0}, {"mm", 1.0}, {"in", 25.4}};
  const char* best = nullptr;
  double best_size = 0;
  for (const auto& [name, factor] : units) {
    const double size = in_file_units * factor;
    if (size < plausible_object_min_mm || size > plausible_object_max_mm) continue;
    if (best == nullptr || std::abs(std::log(size / 100.0)) < std::abs(std::log(best_size / 100.0))) {
      best = name;
      best_size = size;
    }
  }
  std::string message = "the mesh is " + mm_text(extent) + " long (its largest extent) as read, outside the " +
                        mm_text(plausible_object_min_mm) + " ... " + mm_text(plausible_object_max_mm) +
                        " of an object a gripper holds; ";
  if (best != nullptr) {
    message += "its unit is likely " + std::string(best) + " (it would be " + mm_text(best_size) + "): set " +
               unit_field + " to " + best;
  } else {
    message += "no usual unit (m, cm, mm, in) makes it so; check the file";
  }
  return message;
}

}  // namespace tipforge
