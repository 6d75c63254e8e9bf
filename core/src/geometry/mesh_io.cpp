#include "blendmetric/geometry/mesh_io.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"

namespace blendmetric {
namespace {

constexpr size_t kMaxLine = 1 << 16;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Splits [begin, end) at whitespace into at most `max` tokens.
struct Tokens {
  std::vector<std::string_view> items;
  void split(const char* begin, const char* end) {
    items.clear();
    const char* p = begin;
    while (p < end) {
      while (p < end && is_space(*p)) ++p;
      const char* s = p;
      while (p < end && !is_space(*p)) ++p;
      if (p > s) items.emplace_back(s, static_cast<size_t>(p - s));
    }
  }
};

bool to_double(std::string_view s, double& v) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b < e && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, v);
  return ec == std::errc() && ptr == e;
}

bool to_long(std::string_view s, long& v) {
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && ptr == s.data() + s.size() && !s.empty();
}

}  // namespace

Mesh parse_obj(const std::string& text, const std::string& file) {
  std::vector<double> coords;
  std::vector<int> offsets{0};
  std::vector<long> face_index;  // raw 1-based (positive) or resolved indices
  std::vector<long> face_line;   // line of each face, for range errors
  std::vector<MeshMaterial> materials;
  std::vector<int> face_material;  // per face, once a usemtl was seen
  int material = -1;
  Tokens tok;
  long line = 0;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    const char* eol = static_cast<const char*>(memchr(p, '\n', static_cast<size_t>(end - p)));
    if (!eol) eol = end;
    ++line;
    if (static_cast<size_t>(eol - p) > kMaxLine) throw InputError(file, line, "line too long");
    tok.split(p, eol);
    p = eol + 1;
    if (tok.items.empty() || tok.items[0][0] == '#') continue;
    const std::string_view key = tok.items[0];
    if (key == "v") {
      if (tok.items.size() < 4) throw InputError(file, line, "vertex needs 3 coordinates");
      for (int k = 1; k <= 3; ++k) {
        double v = 0;
        if (!to_double(tok.items[k], v)) {
          throw InputError(file, line, "bad vertex coordinate '" + std::string(tok.items[k]) + "'");
        }
        if (!std::isfinite(v)) throw InputError(file, line, "non-finite vertex coordinate");
        coords.push_back(v);
      }
      if (coords.size() / 3 > static_cast<size_t>(INT32_MAX / 2)) {
        throw InputError(file, line, "too many vertices");
      }
    } else if (key == "f") {
      if (tok.items.size() < 4) throw InputError(file, line, "face needs at least 3 vertices");
      const long nv = static_cast<long>(coords.size() / 3);
      for (size_t k = 1; k < tok.items.size(); ++k) {
        std::string_view s = tok.items[k];
        s = s.substr(0, s.find('/'));
        long idx = 0;
        if (!to_long(s, idx) || idx == 0) {
          throw InputError(file, line, "bad face index '" + std::string(tok.items[k]) + "'");
        }
        if (idx < 0) {  // relative to the vertices read so far
          idx = nv + idx + 1;
          if (idx <= 0) throw InputError(file, line, "relative face index out of range");
        }
        face_index.push_back(idx);
      }
      offsets.push_back(static_cast<int>(face_index.size()));
      face_line.push_back(line);
      face_material.push_back(material);
    } else if (key == "usemtl" && tok.items.size() >= 2) {
      const std::string name(tok.items[1]);
      material = -1;
      for (size_t m = 0; m < materials.size(); ++m) {
        if (materials[m].name == name) material = static_cast<int>(m);
      }
      if (material < 0) {
        if (materials.size() >= 4096) throw InputError(file, line, "too many materials");
        material = static_cast<int>(materials.size());
        materials.push_back({name, std::nullopt, 1.0});
      }
    }
    // vt, vn, vp, g, o, s, l, mtllib and unknown statements carry nothing we use.
  }

  Mesh mesh;
  const long nv = static_cast<long>(coords.size() / 3);
  if (nv == 0) throw InputError(file, 0, "mesh has no vertices");
  if (face_line.empty()) throw InputError(file, 0, "mesh has no faces");
  mesh.vertices = Eigen::Map<Positions>(coords.data(), nv, 3);
  mesh.polygon_offsets = std::move(offsets);
  mesh.polygon_indices.resize(face_index.size());
  for (size_t f = 0; f + 1 < mesh.polygon_offsets.size(); ++f) {
    for (int k = mesh.polygon_offsets[f]; k < mesh.polygon_offsets[f + 1]; ++k) {
      const long idx = face_index[k];
      if (idx > nv) {
        throw InputError(file, face_line[f],
                         "face index " + std::to_string(idx) + " out of range (" +
                             std::to_string(nv) + " vertices)");
      }
      mesh.polygon_indices[k] = static_cast<int>(idx - 1);
    }
  }
  if (!materials.empty()) {
    mesh.materials = std::move(materials);
    mesh.polygon_material = std::move(face_material);
  }
  triangulate_polygons(mesh);
  return mesh;
}

void read_mtl_colors(const std::string& text, std::vector<MeshMaterial>& materials) {
  Tokens tok;
  MeshMaterial* current = nullptr;
  const char* p = text.data();
  const char* end = p + text.size();
  auto value = [&](size_t i, double& v) {
    return i < tok.items.size() && to_double(tok.items[i], v) && std::isfinite(v);
  };
  while (p < end) {
    const char* eol = static_cast<const char*>(memchr(p, '\n', static_cast<size_t>(end - p)));
    if (!eol) eol = end;
    tok.split(p, std::min(eol, p + kMaxLine));
    p = eol + 1;
    if (tok.items.empty()) continue;
    const std::string_view key = tok.items[0];
    if (key == "newmtl" && tok.items.size() >= 2) {
      current = nullptr;
      for (auto& m : materials) {
        if (m.name == tok.items[1]) current = &m;
      }
    } else if (current && key == "Kd") {
      std::array<double, 3> c{};
      if (value(1, c[0]) && value(2, c[1]) && value(3, c[2])) {
        for (double& x : c) x = std::clamp(x, 0.0, 1.0);
        current->color = c;
      }
    } else if (current && (key == "d" || key == "Tr")) {
      double v;
      if (value(1, v)) current->opacity = std::clamp(key == "d" ? v : 1.0 - v, 0.0, 1.0);
    }
  }
}

namespace {

// A PLY or OFF header's element counts checked against the file's size before OpenMesh
// allocates for them (a header claiming 2e9 vertices in a 100-byte file): each vertex
// takes at least 6 bytes ("0 0 0\n"; 12 in binary) and each face at least 2.
void check_header_counts(const std::filesystem::path& path, const std::string& ext) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "cannot open file");
  const auto bytes = static_cast<double>(std::filesystem::file_size(path));
  double vertices = 0, faces = 0;
  std::string line;
  if (ext == ".ply") {
    for (int n = 0; n < 200 && std::getline(in, line); ++n) {
      std::istringstream ls(line);
      std::string word, kind;
      double count = 0;
      ls >> word;
      if (word == "end_header") break;
      if (word == "element" && ls >> kind >> count) {
        if (kind == "vertex") vertices = count;
        if (kind == "face") faces = count;
      }
    }
  } else if (ext == ".off") {
    // "OFF" (possibly with the counts on the same line), comments with '#'.
    std::string tokens;
    for (int n = 0; n < 50 && std::getline(in, line); ++n) {
      if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
      tokens += " " + line;
      std::istringstream ts(tokens);
      std::string head;
      ts >> head;
      if (ts >> vertices >> faces) break;
    }
  }
  if (!(vertices >= 0) || !(faces >= 0) || 6 * vertices + 2 * faces > bytes + 16) {
    char what[160];
    std::snprintf(what, sizeof what,
                  "the header claims %.0f vertices and %.0f faces, more than its %.0f bytes hold",
                  vertices, faces, bytes);
    throw InputError(path.string(), 0, what);
  }
}

}  // namespace

namespace {

// The colours of an OBJ's materials from its `mtllib` file: only a file in the OBJ's own
// folder (no absolute path, no ".."), at most 4 MiB; a missing or unreadable library
// leaves the materials without colours (appearance only, never an error).
void read_material_library(const std::string& obj_text, const std::filesystem::path& obj_path,
                           std::vector<MeshMaterial>& materials) {
  std::string name;
  for (size_t at = 0; at < obj_text.size() && name.empty();) {
    size_t eol = obj_text.find('\n', at);
    if (eol == std::string::npos) eol = obj_text.size();
    if (obj_text.compare(at, 7, "mtllib ") == 0) {
      name = obj_text.substr(at + 7, std::min(eol - at - 7, size_t{4096}));
      while (!name.empty() && is_space(name.back())) name.pop_back();
      while (!name.empty() && is_space(name.front())) name.erase(name.begin());
    }
    at = eol + 1;
  }
  const std::filesystem::path rel(name);
  if (name.empty() || rel.is_absolute()) return;
  for (const auto& part : rel) {
    if (part == "..") return;
  }
  const std::filesystem::path file = obj_path.parent_path() / rel;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec) ||
      std::filesystem::file_size(file, ec) > (4u << 20) || ec)
    return;
  try {
    read_mtl_colors(read_file(file), materials);
  } catch (const InputError&) {
  }
}

}  // namespace

Mesh read_mesh(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // A pipe or /dev/fd/N (`--reference <(cat face.obj)`, /dev/stdin) has no extension and
  // no size for OpenMesh's readers: it, and any name without an extension, is OBJ text.
  std::error_code ec;
  const bool regular = std::filesystem::is_regular_file(path, ec);
  const bool stream =
      !regular && std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec);
  if (ext == ".obj" || ext.empty() || stream) {
    const std::string text = read_file(path);
    Mesh mesh = parse_obj(text, path.string());
    if (!mesh.materials.empty() && regular) read_material_library(text, path, mesh.materials);
    return mesh;
  }
  if (!std::filesystem::exists(path)) throw InputError(path.string(), 0, "cannot open file");
  check_header_counts(path, ext);
  OpenMesh::PolyMesh_ArrayKernelT<> om;
  // OpenMesh reports problems on its own streams ("ImporterT: ..."); the one line the
  // user sees is ours.
  omerr().disable();
  omlog().disable();
  omout().disable();
  bool ok = false;
  try {
    ok = OpenMesh::IO::read_mesh(om, path.string());
  } catch (const std::bad_alloc&) {
    ok = false;
  } catch (const std::length_error&) {
    ok = false;
  }
  omerr().enable();
  omlog().enable();
  omout().enable();
  if (!ok) throw InputError(path.string(), 0, "OpenMesh cannot read this mesh");
  Mesh mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(om.n_vertices()), 3);
  for (auto v : om.vertices()) {
    const auto& q = om.point(v);
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(q[k])) {
        throw InputError(path.string(), 0,
                         "non-finite coordinate at vertex " + std::to_string(v.idx()));
      }
      mesh.vertices(v.idx(), k) = q[k];
    }
  }
  for (auto f : om.faces()) {
    for (auto v : om.fv_range(f)) mesh.polygon_indices.push_back(v.idx());
    mesh.polygon_offsets.push_back(static_cast<int>(mesh.polygon_indices.size()));
  }
  if (mesh.num_vertices() == 0) throw InputError(path.string(), 0, "mesh has no vertices");
  if (mesh.num_polygons() == 0) throw InputError(path.string(), 0, "mesh has no faces");
  triangulate_polygons(mesh);
  return mesh;
}

void write_obj(const std::filesystem::path& path, const Mesh& mesh) {
  write_obj(path, mesh, mesh.vertices);
}

void write_obj(const std::filesystem::path& path, const Mesh& mesh, const Positions& positions) {
  AtomicFile file(path);
  auto& out = file.stream();
  std::string buf;
  char tmp[96];
  for (Eigen::Index i = 0; i < positions.rows(); ++i) {
    const int n = std::snprintf(tmp, sizeof tmp, "v %.9g %.9g %.9g\n", positions(i, 0),
                                positions(i, 1), positions(i, 2));
    buf.append(tmp, static_cast<size_t>(n));
  }
  // Material groups are kept by name (their colours live in the source's MTL file).
  const bool materials = mesh.polygon_material.size() == static_cast<size_t>(mesh.num_polygons());
  int current = -1;
  for (int f = 0; f < mesh.num_polygons(); ++f) {
    if (materials && mesh.polygon_material[static_cast<size_t>(f)] != current) {
      current = mesh.polygon_material[static_cast<size_t>(f)];
      if (current >= 0 && current < static_cast<int>(mesh.materials.size())) {
        buf += "usemtl " + mesh.materials[static_cast<size_t>(current)].name + "\n";
      }
    }
    buf += 'f';
    for (int k = mesh.polygon_offsets[f]; k < mesh.polygon_offsets[f + 1]; ++k) {
      buf += ' ';
      buf += std::to_string(mesh.polygon_indices[k] + 1);
    }
    buf += '\n';
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  file.commit();
}

}  // namespace blendmetric
