// URDF and xacro files of a printed tip (docs/ros.md). The numbers of the Baxter finger come from
// rethink_ee_description 1.2.0 (standard_narrow.xacro): finger_width 0.01725 m, finger_length
// 0.075 m, the finger's collision box and its inertial block; the tip macro's interface and the
// π turn of the left finger's tip from its fingertip files (basic_soft_tip.xacro).

#include "tipforge/ros/urdf.hpp"

#include "tipforge/core/atomic_file.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace tipforge {
namespace {

/// A number in a URDF attribute: 9 significant digits (sub-micrometre for lengths of metres).
std::string num(double value) {
  if (std::abs(value) < 1e-15) return "0";
  return format_number(value, 9);
}

std::string xyz(const Eigen::Vector3d& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

bool valid_tip_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
  });
}

/// The end of both xacro macros: the fixed joint from the macro's parent link to the tip.
constexpr const char* xacro_macro_end =
    "    <joint name=\"${parent_link}_tip_joint\" type=\"fixed\">\n"
    "      <xacro:insert_block name=\"joint_origin\"/>\n"
    "      <parent link=\"${parent_link}\"/>\n"
    "      <child link=\"${parent_link}_tip\"/>\n"
    "    </joint>\n"
    "  </xacro:macro>\n"
    "</robot>\n";

std::string inertia_element(const Eigen::Matrix3d& i) {
  return "<inertia ixx=\"" + num(i(0, 0)) + "\" ixy=\"" + num(i(0, 1)) + "\" ixz=\"" + num(i(0, 2)) + "\" iyy=\"" +
         num(i(1, 1)) + "\" iyz=\"" + num(i(1, 2)) + "\" izz=\"" + num(i(2, 2)) + "\"/>";
}

/// The geometry a tip link needs, in the tip frame T, SI.
struct TipGeometry {
  std::string mesh_uri;
  MassProperties mass;
  Eigen::AlignedBox3d box;
};

/// The tip's link (visual mesh, collision box, inertial), plain URDF, in T.
std::string tip_link(const std::string& link, const TipGeometry& g, const std::string& indent) {
  std::ostringstream s;
  s << indent << "<link name=\"" << link << "\">\n"
    << indent << "  <visual>\n"
    << indent << "    <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n"
    << indent << "    <geometry><mesh filename=\"" << escape_markup(g.mesh_uri)
    << "\" scale=\"0.001 0.001 0.001\"/></geometry>\n"
    << indent << "  </visual>\n"
    << indent << "  <collision>\n"
    << indent << "    <origin xyz=\"" << xyz(g.box.center()) << "\" rpy=\"0 0 0\"/>\n"
    << indent << "    <geometry><box size=\"" << xyz(g.box.sizes()) << "\"/></geometry>\n"
    << indent << "  </collision>\n"
    << indent << "  <inertial>\n"
    << indent << "    <origin xyz=\"" << xyz(g.mass.centre_m) << "\" rpy=\"0 0 0\"/>\n"
    << indent << "    <mass value=\"" << num(g.mass.mass_kg) << "\"/>\n"
    << indent << "    " << inertia_element(g.mass.inertia_kg_m2) << "\n"
    << indent << "  </inertial>\n"
    << indent << "</link>\n";
  return s.str();
}

std::string header_comment(const std::string& name, const TipGeometry& g, double density) {
  std::ostringstream s;
  s << "<!-- tipforge tip " << name << " (docs/ros.md). Mesh: the tip's STL in mm, scaled by 0.001; collision: its\n"
    << "     bounding box; mass and inertia: the solid's volume " << num(g.mass.volume_m3 * 1e6)
    << " cm^3 at a density of " << num(density) << " kg/m^3\n"
    << "     (TPU 95A is 1210; a print with sparse infill weighs less). -->\n";
  return s.str();
}

std::string baxter_urdf(const std::string& name, const TipGeometry& g, double density) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
    << header_comment(name, g, density)
    << "<!-- The right standard_narrow finger of the Baxter electric gripper (rethink_ee_description\n"
    << "     standard_narrow.xacro, reflect = -1) and the tip on it. The tip's link and joint, between the\n"
    << "     markers below, are the snippet for a robot description that has the finger. -->\n"
    << "<robot name=\"tipforge_tip_" << name << "\">\n"
    << "  <link name=\"right_gripper_r_finger\">\n"
    << "    <collision>\n"
    << "      <origin xyz=\"0 -0.01725 0.04\" rpy=\"0 0 0\"/>\n"
    << "      <geometry><box size=\"0.01 0.0135 0.075\"/></geometry>\n"
    << "    </collision>\n"
    << "    <inertial>\n"
    << "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n"
    << "      <mass value=\"0.02\"/>\n"
    << "      <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/>\n"
    << "    </inertial>\n"
    << "  </link>\n"
    << "  <!-- tipforge tip snippet: begin -->\n"
    << tip_link("right_gripper_r_finger_tip", g, "  ")
    << "  <joint name=\"right_gripper_r_finger_tip_joint\" type=\"fixed\">\n"
    << "    <origin xyz=\"0 -0.01725 0.075\" rpy=\"0 0 0\"/>\n"
    << "    <parent link=\"right_gripper_r_finger\"/>\n"
    << "    <child link=\"right_gripper_r_finger_tip\"/>\n"
    << "  </joint>\n"
    << "  <!-- tipforge tip snippet: end -->\n"
    << "</robot>\n";
  return s.str();
}

/// "${-g_reflect*(v)}": the x and y of a point of the right finger's tip frame on either finger
/// (the left finger's tip is turned half a turn about z, as in rethink's fingertip files).
std::string reflected(double v) {
  return "${-g_reflect*(" + num(v) + ")}";
}

std::string baxter_xacro(const std::string& name, const TipGeometry& g, double density) {
  const Eigen::Vector3d c = g.box.center();
  const Eigen::Vector3d m = g.mass.centre_m;
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
    << header_comment(name, g, density)
    << "<!-- A fingertip for rethink_ee_description: copy this file to urdf/electric_gripper/fingers/tip_" << name
    << ".xacro\n"
    << "     and the STL to meshes/electric_gripper/fingers/, then give the gripper finger_tip:=tip_" << name << ".\n"
    << "     The macro is the one every rethink fingertip file defines; the tip is turned by pi on the\n"
    << "     left finger (reflect = 1) like theirs. The tip is shaped for an inner grasp. -->\n"
    << "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\" name=\"tip_" << name << "\">\n"
    << "  <xacro:macro name=\"finger_tip_xacro\" params=\"parent_link reflect grasp *joint_origin\">\n"
    << "    <xacro:property name=\"g_reflect\" value=\"${reflect}\" scope=\"local\"/>\n"
    << "    <xacro:if value=\"${grasp == 'outer'}\">\n"
    << "      <xacro:property name=\"g_reflect\" value=\"${-reflect}\" scope=\"local\"/>\n"
    << "    </xacro:if>\n"
    << "    <link name=\"${parent_link}_tip\">\n"
    << "      <visual>\n"
    << "        <origin rpy=\"0 0 ${pi*(g_reflect+1)/2}\" xyz=\"0 0 0\"/>\n"
    << "        <geometry><mesh filename=\"" << escape_markup(g.mesh_uri)
    << "\" scale=\"0.001 0.001 0.001\"/></geometry>\n"
    << "      </visual>\n"
    << "      <collision>\n"
    << "        <origin rpy=\"0 0 ${pi*(g_reflect+1)/2}\" xyz=\"" << reflected(c.x()) << " " << reflected(c.y()) << " "
    << num(c.z()) << "\"/>\n"
    << "        <geometry><box size=\"" << xyz(g.box.sizes()) << "\"/></geometry>\n"
    << "      </collision>\n"
    << "      <inertial>\n"
    << "        <origin rpy=\"0 0 ${pi*(g_reflect+1)/2}\" xyz=\"" << reflected(m.x()) << " " << reflected(m.y()) << " "
    << num(m.z()) << "\"/>\n"
    << "        <mass value=\"" << num(g.mass.mass_kg) << "\"/>\n"
    << "        " << inertia_element(g.mass.inertia_kg_m2) << "\n"
    << "      </inertial>\n"
    << "    </link>\n"
    << xacro_macro_end;
  return s.str();
}

std::string generic_urdf(const std::string& name, const std::string& mount, const TipGeometry& g, double density) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
    << header_comment(name, g, density) << "<!-- The tip on a finger link whose frame is the tip frame of mount '"
    << escape_markup(mount) << "'. -->\n"
    << "<robot name=\"tipforge_tip_" << name << "\">\n"
    << "  <link name=\"finger\"/>\n"
    << "  <!-- tipforge tip snippet: begin -->\n"
    << tip_link("finger_tip_" + name, g, "  ") << "  <joint name=\"finger_tip_" << name << "_joint\" type=\"fixed\">\n"
    << "    <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n"
    << "    <parent link=\"finger\"/>\n"
    << "    <child link=\"finger_tip_" << name << "\"/>\n"
    << "  </joint>\n"
    << "  <!-- tipforge tip snippet: end -->\n"
    << "</robot>\n";
  return s.str();
}

std::string generic_xacro(const std::string& name, const TipGeometry& g, double density) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
    << header_comment(name, g, density) << "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\" name=\"tip_" << name
    << "\">\n"
    << "  <xacro:macro name=\"tipforge_tip_" << name << "\" params=\"parent_link *joint_origin\">\n"
    << tip_link("${parent_link}_tip", g, "    ") << xacro_macro_end;
  return s.str();
}

}  // namespace

MassProperties mass_properties(const TriangleMesh& mesh_mm, double density_kg_m3) {
  if (!(density_kg_m3 > 0) || !std::isfinite(density_kg_m3)) {
    throw InvalidInput("density: expected a positive number of kg/m^3, got " + num(density_kg_m3));
  }
  // ∫ 1, ∫ x and ∫ x xᵀ over the solid as sums over the tetrahedra (0, a, b, c) of each face.
  double volume = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (std::size_t f = 0; f < mesh_mm.faces.size(); ++f) {
    const Eigen::Vector3d a = mesh_mm.corner(f, 0) * 1e-3;
    const Eigen::Vector3d b = mesh_mm.corner(f, 1) * 1e-3;
    const Eigen::Vector3d c = mesh_mm.corner(f, 2) * 1e-3;
    const double v = a.dot(b.cross(c)) / 6.0;
    const Eigen::Vector3d sum = a + b + c;
    volume += v;
    first += v * sum / 4.0;
    second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  if (!(volume > 0) || !std::isfinite(volume)) {
    throw InvalidInput(
        "mass properties: the mesh encloses no positive volume (expected a closed, outward-oriented "
        "solid), got " +
        num(volume * 1e9) + " mm^3");
  }
  MassProperties p;
  p.volume_m3 = volume;
  p.mass_kg = volume * density_kg_m3;
  p.centre_m = first / volume;
  const Eigen::Matrix3d central = second - volume * p.centre_m * p.centre_m.transpose();
  p.inertia_kg_m2 = density_kg_m3 * (central.trace() * Eigen::Matrix3d::Identity() - central);
  return p;
}

UrdfFiles write_tip_urdf(const std::filesystem::path& dir, const std::string& name, const std::string& stl_file_name,
                         const TriangleMesh& tip_mm, const std::string& mount_name, const UrdfOptions& options) {
  if (!valid_tip_name(name)) {
    throw InvalidInput("tip name '" + name + "': expected letters, digits, '_' and '-' (it names URDF links)");
  }
  const bool baxter = mount_name == "baxter_electric";
  TipGeometry g;
  g.mass = mass_properties(tip_mm, options.density_kg_m3);
  const Eigen::AlignedBox3d box_mm = bounding_box(tip_mm);
  g.box = Eigen::AlignedBox3d(box_mm.min() * 1e-3, box_mm.max() * 1e-3);
  std::string folder = options.mesh_folder_uri;
  if (folder.empty()) folder = baxter ? "package://rethink_ee_description/meshes/electric_gripper/fingers" : ".";
  g.mesh_uri = folder + "/" + stl_file_name;

  UrdfFiles files;
  files.urdf = dir / ("tip_" + name + ".urdf");
  files.xacro = dir / ("tip_" + name + ".xacro");
  files.mass = g.mass;
  files.collision_box_m = g.box;
  write_text_file_atomically(files.urdf, baxter ? baxter_urdf(name, g, options.density_kg_m3)
                                                : generic_urdf(name, mount_name, g, options.density_kg_m3));
  write_text_file_atomically(files.xacro, baxter ? baxter_xacro(name, g, options.density_kg_m3)
                                                 : generic_xacro(name, g, options.density_kg_m3));
  return files;
}

}  // namespace tipforge
