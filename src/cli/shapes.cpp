// tipforge shapes --out DIR [--format stl|3mf|ply] | --list: the built-in training shapes of
// tipforge/geometry/shapes.hpp, written as mesh files (mm) or listed.

#include "tipforge/geometry/shapes.hpp"
#include "commands.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/io/mesh_io.hpp"

#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

namespace tipforge::cli {
namespace {

struct ShapesOptions {
  std::filesystem::path out;   ///< output folder (created when missing)
  std::string format = "stl";  ///< stl, 3mf or ply
  bool list = false;           ///< list the shapes instead of writing them
};

void write_mesh(const std::filesystem::path& path, const std::string& format, const TriangleMesh& mesh) {
  if (format == "stl") {
    write_stl(path, mesh);
  } else if (format == "3mf") {
    write_3mf(path, mesh);
  } else {
    write_ply(path, mesh);
  }
}

int run_shapes(const ShapesOptions& options) {
  if (options.list) {
    for (const auto& name : training_shape_names()) {
      const ExampleShape shape = make_training_shape(name);
      std::cout << std::left << std::setw(18) << shape.name << shape.description << '\n';
    }
    return 0;
  }
  for (const auto& name : training_shape_names()) {
    const ExampleShape shape = make_training_shape(name);
    const std::filesystem::path path = options.out / (shape.name + "." + options.format);
    write_mesh(path, options.format, shape.mesh);
    std::ostringstream message;
    message << "wrote " << path.string() << " (" << shape.mesh.faces.size() << " triangles, " << std::setprecision(7)
            << shape.analytic_volume_mm3 << " mm^3): " << shape.description;
    log_info(message.str());
  }
  return 0;
}

}  // namespace

void add_shapes_command(CLI::App& app, Context& context) {
  auto options = std::make_shared<ShapesOptions>();
  CLI::App* command = app.add_subcommand(
      "shapes", "Write the built-in training shapes (box, cylinder, sphere, cone, prisms) as mesh files in mm");
  CLI::Option* out =
      command->add_option("--out", options->out, "Output folder (created when missing)")->type_name("DIR");
  command->add_option("--format", options->format, "File format: stl (binary), 3mf or ply (default stl)")
      ->check(CLI::IsMember({"stl", "3mf", "ply"}))
      ->type_name("FORMAT");
  CLI::Option* list =
      command->add_flag("--list", options->list, "List the shapes and their sizes instead")->excludes(out);
  command->callback([&context, options, out, list] {
    if (out->count() == 0 && list->count() == 0) throw CLI::RequiredError("--out (or --list)");
    context.action = [options] { return run_shapes(*options); };
  });
}

}  // namespace tipforge::cli
