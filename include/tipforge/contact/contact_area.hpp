#pragma once
/// \file
/// Contact areas (paper §III-A, eq. 1–2): the sampled object points inside the fingertip's cuboid,
/// expressed in the fingertip frame F.

#include "tipforge/core/pad_size.hpp"
#include "tipforge/core/point_cloud.hpp"
#include "tipforge/core/rigid_transform.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace tipforge {

/// The cuboid ψ of eq. 1 in the fingertip frame F: |x| ≤ w/2, |y| ≤ l/2, |z| ≤ h/2 (mm).
/// Defaults are those of the job's `fingertip` section (FingertipSpec).
struct PadBox {
  double width_mm = 15.0;   ///< w, extent along X^F, mm
  double length_mm = 20.0;  ///< l, extent along Y^F (finger direction), mm
  double depth_mm = 10.0;   ///< h, extent along Z^F, mm

  /// The pad footprint w × l (the fit's and the solid's pad size).
  [[nodiscard]] PadSize footprint() const { return {width_mm, length_mm}; }
};

/// One contact area C_i^F of eq. 2.
struct ContactArea {
  std::string object;           ///< name of the object (ObjectSpec::name)
  std::size_t grasp_index = 0;  ///< index of the grasp in the object's grasp list (ContactSet::objects)
  int finger = 1;               ///< 1 or 2
  std::string label;            ///< the grasp's label (edge, corner, curved, auto, ...)
  RigidTransform frame;  ///< F → object frame (mm): origin at the contact, Z^F the pad normal toward the object
  std::vector<Eigen::Vector3d> points;   ///< sampled object points in F, mm
  std::vector<Eigen::Vector3d> normals;  ///< their unit outward object normals in F (z < 0: facing the pad)

  /// Number of points |C_i^F|.
  [[nodiscard]] std::size_t size() const { return points.size(); }
  /// "object grasp g finger f" for messages.
  [[nodiscard]] std::string describe() const;
};

/// Eq. 1–2: the points of `cloud` (object frame, mm, with normals) inside `box` placed in the
/// fingertip frame `frame` (F → object), keeping only points whose outward normal faces the pad
/// (n · Z^F < 0) so the far side of a thin object is never picked up. Points and normals are
/// returned in F, in cloud order. The identity fields (object, grasp, finger, label) are left
/// default for the caller.
/// \pre cloud.normals.size() == cloud.points.size(); box extents > 0
/// \throws InvalidInput when the cloud has no normals or the box is not positive
[[nodiscard]] ContactArea extract_contact_area(const PointCloud& cloud, const RigidTransform& frame,
                                               const PadBox& box = {});

}  // namespace tipforge
