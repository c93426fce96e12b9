// 3MF package writer (libzip, built in memory so that the file itself is written atomically) and a
// small reader of the model's declared unit (assimp ignores it).

#include "mesh_io_internal.hpp"

#include "tipforge/core/errors.hpp"
#include "tipforge/core/format.hpp"
#include "tipforge/core/version.hpp"

#include <zip.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace tipforge::io_detail {
namespace {

constexpr const char* content_types =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<Types xmlns=\"http://schemas.openxmlformats.org/package/2006/content-types\">\n"
    " <Default Extension=\"rels\" ContentType=\"application/vnd.openxmlformats-package.relationships+xml\"/>\n"
    " <Default Extension=\"model\" ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"/>\n"
    "</Types>\n";

constexpr const char* relationships =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<Relationships xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\">\n"
    " <Relationship Target=\"/3D/3dmodel.model\" Id=\"rel0\" "
    "Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/>\n"
    "</Relationships>\n";

/// Appends a coordinate in fixed notation with 6 decimals (1 nm), trailing zeros removed.
void append_number(std::string& out, double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, 6);
  std::string_view text(buffer, ec == std::errc() ? static_cast<std::size_t>(end - buffer) : 0);
  if (text.find('.') != std::string_view::npos) {
    while (text.back() == '0') text.remove_suffix(1);
    if (text.back() == '.') text.remove_suffix(1);
  }
  if (text == "-0") text = "0";
  out.append(text.data(), text.size());
}

/// One <object> with its mesh (vertices and triangles).
void append_object(std::string& xml, int id, const std::string& name, const TriangleMesh& mesh) {
  xml += "  <object id=\"" + std::to_string(id) + "\" type=\"model\"";
  if (!name.empty()) xml += " name=\"" + escape_markup(name) + "\"";
  xml +=
      ">\n"
      "   <mesh>\n"
      "    <vertices>\n";
  for (const Eigen::Vector3d& v : mesh.vertices) {
    xml += "     <vertex x=\"";
    append_number(xml, v.x());
    xml += "\" y=\"";
    append_number(xml, v.y());
    xml += "\" z=\"";
    append_number(xml, v.z());
    xml += "\"/>\n";
  }
  xml += "    </vertices>\n    <triangles>\n";
  for (const auto& face : mesh.faces) {
    xml += "     <triangle v1=\"" + std::to_string(face[0]) + "\" v2=\"" + std::to_string(face[1]) + "\" v3=\"" +
           std::to_string(face[2]) + "\"/>\n";
  }
  xml +=
      "    </triangles>\n"
      "   </mesh>\n"
      "  </object>\n";
}

/// The model of `objects` (name, mesh in mm): one object and one build item each.
std::string model_xml(const std::vector<std::pair<std::string, const TriangleMesh*>>& objects) {
  std::size_t size = 1024;
  for (const auto& object : objects) size += 64 * object.second->vertices.size() + 48 * object.second->faces.size();
  std::string xml;
  xml.reserve(size);
  xml +=
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<model unit=\"millimeter\" xml:lang=\"en-US\" "
      "xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\">\n"
      " <metadata name=\"Application\">tipforge ";
  xml += version();
  xml += "</metadata>\n <resources>\n";
  for (std::size_t k = 0; k < objects.size(); ++k) {
    append_object(xml, static_cast<int>(k + 1), objects[k].first, *objects[k].second);
  }
  xml += " </resources>\n <build>\n";
  for (std::size_t k = 0; k < objects.size(); ++k) xml += "  <item objectid=\"" + std::to_string(k + 1) + "\"/>\n";
  xml += " </build>\n</model>\n";
  return xml;
}

struct SourceDeleter {
  void operator()(zip_source_t* source) const { zip_source_free(source); }
};

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what, zip_error_t* error) {
  const std::string reason = error != nullptr ? zip_error_strerror(error) : "unknown error";
  throw IoError(prefix(path) + "cannot build the 3MF package (" + what + "): " + reason);
}

/// The same mesh with vertices sorted by position (x, then y, then z) and faces rotated to start
/// at their smallest index (orientation kept) and sorted: the package's bytes then depend on the
/// geometry only, not on the order a boolean (CGAL corefinement) happened to create vertices in,
/// which varies between identical runs.
TriangleMesh canonical_order(const TriangleMesh& mesh) {
  std::vector<int> order(mesh.vertices.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  const auto position_less = [&](int a, int b) {
    const Eigen::Vector3d& p = mesh.vertices[static_cast<std::size_t>(a)];
    const Eigen::Vector3d& q = mesh.vertices[static_cast<std::size_t>(b)];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    if (p.z() != q.z()) return p.z() < q.z();
    return a < b;
  };
  std::sort(order.begin(), order.end(), position_less);
  std::vector<int> rank(order.size());
  TriangleMesh out;
  out.vertices.reserve(order.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    rank[static_cast<std::size_t>(order[r])] = static_cast<int>(r);
    out.vertices.push_back(mesh.vertices[static_cast<std::size_t>(order[r])]);
  }
  out.faces.reserve(mesh.faces.size());
  for (const auto& face : mesh.faces) {
    std::array<int, 3> t{rank[static_cast<std::size_t>(face[0])], rank[static_cast<std::size_t>(face[1])],
                         rank[static_cast<std::size_t>(face[2])]};
    const auto first = static_cast<std::size_t>(std::min_element(t.begin(), t.end()) - t.begin());
    std::rotate(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(first), t.end());
    out.faces.push_back(t);
  }
  std::sort(out.faces.begin(), out.faces.end());
  return out;
}

/// A fixed entry time (2000-01-01 12:00 UTC, in 2000 in every time zone), so that identical
/// meshes give identical packages whenever they are written.
constexpr time_t entry_time = 946728000;

}  // namespace

std::string build_3mf_package(const std::filesystem::path& path, const TriangleMesh& mesh) {
  return build_3mf_package(path, std::vector<std::pair<std::string, TriangleMesh>>{{"", mesh}});
}

std::string build_3mf_package(const std::filesystem::path& path,
                              const std::vector<std::pair<std::string, TriangleMesh>>& objects) {
  std::vector<TriangleMesh> ordered;
  ordered.reserve(objects.size());
  for (const auto& object : objects) ordered.push_back(canonical_order(object.second));
  std::vector<std::pair<std::string, const TriangleMesh*>> named;
  for (std::size_t k = 0; k < objects.size(); ++k) named.emplace_back(objects[k].first, &ordered[k]);
  const std::string model = model_xml(named);
  zip_error_t error;
  zip_error_init(&error);
  std::unique_ptr<zip_source_t, SourceDeleter> buffer(zip_source_buffer_create(nullptr, 0, 0, &error));
  if (!buffer) fail(path, "buffer", &error);
  zip_source_keep(buffer.get());  // keep the in-memory archive alive after zip_close
  zip_t* archive = zip_open_from_source(buffer.get(), ZIP_TRUNCATE, &error);
  if (archive == nullptr) {
    zip_source_free(buffer.get());  // drop the reference zip_open_from_source did not take
    fail(path, "open", &error);
  }
  struct Entry {
    const char* name;
    const char* data;
    std::size_t size;
  };
  const Entry entries[] = {{"[Content_Types].xml", content_types, std::char_traits<char>::length(content_types)},
                           {"_rels/.rels", relationships, std::char_traits<char>::length(relationships)},
                           {"3D/3dmodel.model", model.data(), model.size()}};
  for (const Entry& entry : entries) {
    zip_source_t* source = zip_source_buffer(archive, entry.data, entry.size, 0);
    const zip_int64_t index =
        source == nullptr ? -1 : zip_file_add(archive, entry.name, source, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8);
    // Fast deflate: the model is repetitive XML, level 1 already shrinks it ~4x at a fraction of
    // the default level's time.
    if (index < 0 || zip_set_file_compression(archive, static_cast<zip_uint64_t>(index), ZIP_CM_DEFLATE, 1) < 0 ||
        zip_file_set_mtime(archive, static_cast<zip_uint64_t>(index), entry_time, 0) < 0) {
      if (source != nullptr && index < 0) zip_source_free(source);
      const std::string reason = zip_strerror(archive);
      zip_discard(archive);
      throw IoError(prefix(path) + "cannot add " + entry.name + " to the 3MF package: " + reason);
    }
  }
  if (zip_close(archive) < 0) {
    const std::string reason = zip_strerror(archive);
    zip_discard(archive);
    throw IoError(prefix(path) + "cannot finish the 3MF package: " + reason);
  }
  if (zip_source_open(buffer.get()) < 0) fail(path, "reopen", zip_source_error(buffer.get()));
  std::string bytes;
  if (zip_source_seek(buffer.get(), 0, SEEK_END) < 0) fail(path, "seek", zip_source_error(buffer.get()));
  const zip_int64_t size = zip_source_tell(buffer.get());
  if (size < 0 || zip_source_seek(buffer.get(), 0, SEEK_SET) < 0) fail(path, "tell", zip_source_error(buffer.get()));
  bytes.resize(static_cast<std::size_t>(size));
  const zip_int64_t got = zip_source_read(buffer.get(), bytes.data(), static_cast<zip_uint64_t>(size));
  zip_source_close(buffer.get());
  if (got != size) fail(path, "read back", zip_source_error(buffer.get()));
  return bytes;
}

std::string read_3mf_unit(const std::filesystem::path& path) {
  int code = 0;
  zip_t* archive = zip_open(path.c_str(), ZIP_RDONLY, &code);
  if (archive == nullptr) return {};
  std::string unit;
  const zip_int64_t entries = zip_get_num_entries(archive, 0);
  for (zip_int64_t i = 0; i < entries && unit.empty(); ++i) {
    const char* name = zip_get_name(archive, static_cast<zip_uint64_t>(i), 0);
    const std::string entry = name != nullptr ? name : "";
    if (entry.size() < 6 || entry.compare(entry.size() - 6, 6, ".model") != 0) continue;
    zip_file_t* file = zip_fopen_index(archive, static_cast<zip_uint64_t>(i), 0);
    if (file == nullptr) continue;
    std::string head(4096, '\0');
    const zip_int64_t got = zip_fread(file, head.data(), head.size());
    zip_fclose(file);
    head.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
    const std::size_t model = head.find("<model");
    if (model == std::string::npos) continue;
    const std::size_t close = head.find('>', model);
    const std::string tag = head.substr(model, close == std::string::npos ? std::string::npos : close - model);
    const std::size_t attribute = tag.find(" unit=");
    if (attribute == std::string::npos || attribute + 7 >= tag.size()) {
      unit = "millimeter";
      continue;
    }
    const char quote = tag[attribute + 6];
    const std::size_t end = tag.find(quote, attribute + 7);
    unit = tag.substr(attribute + 7, end == std::string::npos ? std::string::npos : end - attribute - 7);
  }
  zip_close(archive);
  return unit;
}

}  // namespace tipforge::io_detail
