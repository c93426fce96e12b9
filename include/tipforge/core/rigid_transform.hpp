#pragma once
/// \file
/// Rigid transform between right-handed frames (rotation + translation, mm).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tipforge {

/// Maps points of a local frame into its parent: p_parent = rotation · p_local + translation.
/// The columns of `rotation` are the local X, Y, Z axes expressed in the parent frame.
struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< orthonormal, det = +1
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   ///< local origin in the parent, mm

  /// Local point → parent point.
  [[nodiscard]] Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  /// Local direction → parent direction (no translation).
  [[nodiscard]] Eigen::Vector3d apply_direction(const Eigen::Vector3d& v) const { return rotation * v; }
  /// Parent point → local point.
  [[nodiscard]] Eigen::Vector3d apply_inverse(const Eigen::Vector3d& p) const {
    return rotation.transpose() * (p - translation);
  }
  /// The inverse transform (parent → local).
  [[nodiscard]] RigidTransform inverse() const { return {rotation.transpose(), -(rotation.transpose() * translation)}; }
  /// Composition: (this ∘ other)(p) = this(other(p)).
  [[nodiscard]] RigidTransform operator*(const RigidTransform& other) const {
    return {rotation * other.rotation, rotation * other.translation + translation};
  }
  /// Homogeneous 4×4 matrix.
  [[nodiscard]] Eigen::Matrix4d matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = rotation;
    m.topRightCorner<3, 1>() = translation;
    return m;
  }
};

/// Right-handed frame with origin `origin`, Z axis along `z` and Y axis along the part of
/// `y_hint` orthogonal to Z; X = Y × Z. This is the fingertip frame F (docs/architecture.md, "Frames") when
/// z is the pad normal toward the object and y_hint the finger pointing direction t.
/// \pre |z| > 0 and y_hint not parallel to z
/// \throws InvalidInput when z is zero or y_hint is (nearly) parallel to z
[[nodiscard]] RigidTransform frame_from_z_and_y(const Eigen::Vector3d& origin, const Eigen::Vector3d& z,
                                                const Eigen::Vector3d& y_hint);

}  // namespace tipforge
