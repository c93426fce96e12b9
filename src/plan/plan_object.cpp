// PlanObject: an object prepared once for planning (tree, collision grid, sampled cloud and its grid).

#include "plan_object.hpp"

#include "plan_support.hpp"
#include "tipforge/core/mesh_report.hpp"
#include "tipforge/geometry/sampling.hpp"

#include <cmath>

namespace tipforge {

void CloudGrid::build(const PointCloud& cloud, double cell_mm) {
  cell = cell_mm;
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : cloud.points) box.extend(p);
  origin = box.min();
  const Eigen::Vector3d size = box.max() - box.min();
  const auto count_cells = [&] {
    for (std::size_t a = 0; a < 3; ++a) {
      n[a] = std::max(1, static_cast<int>(std::ceil(size[static_cast<Eigen::Index>(a)] / cell + 1e-9)));
    }
  };
  count_cells();
  while (static_cast<double>(n[0]) * n[1] * n[2] > 8e6) {
    cell *= 1.5;
    count_cells();
  }
  const std::size_t cells = static_cast<std::size_t>(n[0]) * n[1] * n[2];
  std::vector<std::uint32_t> index(cloud.size());
  std::vector<std::uint32_t> counts(cells + 1, 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    index[i] = static_cast<std::uint32_t>(flat_cell(cloud.points[i]));
    ++counts[index[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) counts[c + 1] += counts[c];
  start = counts;
  points.resize(cloud.size());
  normals.resize(cloud.size());
  std::vector<std::uint32_t> fill(counts.begin(), counts.end() - 1);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::uint32_t slot = fill[index[i]]++;
    points[slot] = cloud.points[i];
    normals[slot] = cloud.normals[i];
  }
}

PlanObject::PlanObject(TriangleMesh mesh, std::string name, const PlanObjectOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const Stopwatch watch;
  Impl& m = *impl_;
  m.name = std::move(name);
  m.mesh = std::move(mesh);
  m.tree = std::make_unique<AabbTree>(m.mesh);
  m.collision = std::make_unique<CollisionMesh>(m.mesh);
  SamplingOptions sampling;
  sampling.spacing_mm = options.sampling_mm;
  sampling.seed = options.seed;
  sampling.threads = options.threads;
  m.cloud = sample_surface(m.mesh, sampling);
  m.sampling_mm = options.sampling_mm;
  m.grid.build(m.cloud, 5.0);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : m.cloud.points) sum += p;
  m.centroid = sum / static_cast<double>(m.cloud.size());
  m.box = bounding_box(m.mesh);
  m.closed = report_mesh(m.mesh).closed;
  m.seconds = watch.seconds();
}

PlanObject::~PlanObject() = default;
PlanObject::PlanObject(PlanObject&& other) noexcept = default;
PlanObject& PlanObject::operator=(PlanObject&& other) noexcept = default;
const std::string& PlanObject::name() const {
  return impl_->name;
}
const TriangleMesh& PlanObject::mesh() const {
  return impl_->mesh;
}
const PointCloud& PlanObject::cloud() const {
  return impl_->cloud;
}
Eigen::Vector3d PlanObject::centroid() const {
  return impl_->centroid;
}
bool PlanObject::closed() const {
  return impl_->closed;
}
double PlanObject::sampling_mm() const {
  return impl_->sampling_mm;
}
double PlanObject::preparation_seconds() const {
  return impl_->seconds;
}

}  // namespace tipforge
