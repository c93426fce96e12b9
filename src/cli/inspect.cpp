// tipforge inspect MESH [--unit m|cm|mm|<scale>] [--json]: what load_mesh made of a file and its
// MeshReport (closed, manifold, oriented, volume), as a table or as JSON on stdout.

#include "commands.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/mesh_report.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

namespace tipforge::cli {
namespace {

struct InspectOptions {
  std::string mesh;         ///< the mesh file
  std::string unit = "mm";  ///< m, cm, mm or a scale to mm
  bool json = false;        ///< JSON instead of a table
};

nlohmann::json vector_json(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

nlohmann::json report_json(const InspectOptions& options, double scale, const MeshLoadResult& loaded,
                           const MeshReport& report) {
  nlohmann::json j;
  j["file"] = options.mesh;
  j["unit"] = options.unit;
  j["scale_to_mm"] = scale;
  j["vertices"] = report.vertices;
  j["triangles"] = report.triangles;
  j["bbox_mm"] = {{"min", vector_json(report.bbox_min)},
                  {"max", vector_json(report.bbox_max)},
                  {"size", vector_json(report.bbox_max - report.bbox_min)}};
  j["closed"] = report.closed;
  j["manifold"] = report.manifold;
  j["components"] = report.components;
  j["boundary_edges"] = report.boundary_edges;
  j["non_manifold_edges"] = report.non_manifold_edges;
  j["non_manifold_vertices"] = report.non_manifold_vertices;
  j["consistently_oriented"] = report.consistently_oriented;
  j["volume_mm3"] = report.volume_mm3 ? nlohmann::json(*report.volume_mm3) : nlohmann::json(nullptr);
  j["area_mm2"] = report.area_mm2 ? nlohmann::json(*report.area_mm2) : nlohmann::json(nullptr);
  j["degenerate_faces_dropped"] = loaded.degenerate_faces_dropped;
  j["warnings"] = loaded.warnings;
  return j;
}

std::string yes_no(bool value) {
  return value ? "yes" : "no";
}

std::string format_vector(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << std::setprecision(6) << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

void print_table(std::ostream& out, const InspectOptions& options, double scale, const MeshLoadResult& loaded,
                 const MeshReport& report) {
  const auto row = [&out](const std::string& key, const std::string& value) {
    out << std::left << std::setw(26) << key << value << '\n';
  };
  std::ostringstream number;
  const auto fmt = [&number](double value) {
    number.str("");
    number << std::setprecision(8) << value;
    return number.str();
  };
  const Eigen::Vector3d size = report.bbox_max - report.bbox_min;
  row("file", options.mesh);
  row("unit", options.unit + " (x" + fmt(scale) + " to mm)");
  row("vertices", std::to_string(report.vertices));
  row("triangles", std::to_string(report.triangles));
  row("bounding box min (mm)", format_vector(report.bbox_min));
  row("bounding box max (mm)", format_vector(report.bbox_max));
  row("size (mm)", fmt(size.x()) + " x " + fmt(size.y()) + " x " + fmt(size.z()));
  row("closed", yes_no(report.closed));
  row("manifold", yes_no(report.manifold));
  row("consistently oriented", yes_no(report.consistently_oriented));
  row("components", std::to_string(report.components));
  row("boundary edges", std::to_string(report.boundary_edges));
  row("non-manifold edges", std::to_string(report.non_manifold_edges));
  row("non-manifold vertices", std::to_string(report.non_manifold_vertices));
  row("volume (mm^3)", report.volume_mm3 ? fmt(*report.volume_mm3) : "n/a (not closed and oriented)");
  row("area (mm^2)", report.area_mm2 ? fmt(*report.area_mm2) : "n/a");
  row("degenerate faces dropped", std::to_string(loaded.degenerate_faces_dropped));
  row("warnings", std::to_string(loaded.warnings.size()));
  for (const auto& warning : loaded.warnings) out << "  " << warning << '\n';
}

int run_inspect(const InspectOptions& options) {
  const double scale = parse_length_unit(options.unit, "--unit");
  MeshLoadResult loaded = load_mesh(options.mesh, scale);
  if (const std::string warning = unit_size_warning(loaded.mesh, scale, "--unit"); !warning.empty()) {
    log_warning(options.mesh + ": " + warning);
    loaded.warnings.push_back(warning);
  }
  const MeshReport report = report_mesh(loaded.mesh);
  if (options.json) {
    std::cout << report_json(options, scale, loaded, report).dump(2) << '\n';
  } else {
    print_table(std::cout, options, scale, loaded, report);
  }
  return 0;
}

}  // namespace

void add_inspect_command(CLI::App& app, Context& context) {
  auto options = std::make_shared<InspectOptions>();
  CLI::App* command = app.add_subcommand(
      "inspect", "Load a mesh and report its size and topology: closed, 2-manifold, oriented, volume");
  command->add_option("mesh", options->mesh, "Mesh file (STL, OBJ, PLY, OFF, glTF/GLB, 3MF)")
      ->required()
      ->type_name("MESH");
  command->add_option("--unit", options->unit, "Unit of the file: m, cm, mm or a scale to mm (default mm)")
      ->type_name("UNIT");
  command->add_flag("--json", options->json, "Print a JSON object instead of a table");
  command->callback([&context, options] { context.action = [options] { return run_inspect(*options); }; });
}

}  // namespace tipforge::cli
