#include "blendmetric/rig/gltf_rig.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "blendmetric/io/input_error.h"
#include "rig_description.h"
#include "tinygltf_config.h"

namespace blendmetric {
namespace fs = std::filesystem;
namespace tg = tinygltf;

namespace {

// Bounds on what a file may make us allocate (a hostile count must not exhaust memory).
constexpr size_t kMaxElements = size_t{1} << 26;      // per accessor
constexpr size_t kMaxVertices = size_t{1} << 24;      // per rig
constexpr size_t kMaxDeltaEntries = size_t{3} << 27;  // 3N x n doubles (3 GiB)

class Reader {
 public:
  Reader(const tg::Model& model, std::string file) : m_(model), file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError(file_, 0, what); }
  const std::string& file() const { return file_; }

  // Accessor `index` as count x comps values (normalised integers mapped to [0,1] or
  // [-1,1], sparse substitutions applied).
  std::vector<double> floats(int index, int comps, const std::string& what) const {
    const tg::Accessor& a = accessor(index, what);
    if (tg::GetNumComponentsInType(static_cast<uint32_t>(a.type)) != comps)
      fail(what + ": accessor " + std::to_string(index) + " must have " + std::to_string(comps) +
           " components");
    const size_t count = a.count;
    std::vector<double> out(count * static_cast<size_t>(comps), 0.0);
    if (a.bufferView >= 0)
      read_view(a.bufferView, a.byteOffset, a.componentType, a.normalized, comps, count, out.data(),
                what);
    if (a.sparse.isSparse) {
      if (a.sparse.count < 0 || static_cast<size_t>(a.sparse.count) > count)
        fail(what + ": sparse count " + std::to_string(a.sparse.count) + " out of range");
      const size_t n = static_cast<size_t>(a.sparse.count);
      std::vector<double> idx(n), values(n * static_cast<size_t>(comps));
      read_view(a.sparse.indices.bufferView, a.sparse.indices.byteOffset,
                a.sparse.indices.componentType, false, 1, n, idx.data(),
                what + " (sparse indices)");
      read_view(a.sparse.values.bufferView, a.sparse.values.byteOffset, a.componentType,
                a.normalized, comps, n, values.data(), what + " (sparse values)");
      for (size_t i = 0; i < n; ++i) {
        if (!(idx[i] >= 0 && idx[i] < static_cast<double>(count)))
          fail(what + ": sparse index " + std::to_string(idx[i]) + " out of range");
        const size_t at = static_cast<size_t>(idx[i]);
        for (int c = 0; c < comps; ++c)
          out[at * static_cast<size_t>(comps) + static_cast<size_t>(c)] =
              values[i * static_cast<size_t>(comps) + static_cast<size_t>(c)];
      }
    }
    for (double v : out) {
      if (!std::isfinite(v))
        fail(what + ": accessor " + std::to_string(index) + " holds a value that is not finite");
    }
    return out;
  }

  std::vector<int> indices(int index, size_t num_vertices, const std::string& what) const {
    const tg::Accessor& a = accessor(index, what);
    if (a.type != TINYGLTF_TYPE_SCALAR) fail(what + ": index accessor must be SCALAR");
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(what + ": indices must be unsigned integers");
    const std::vector<double> raw = floats(index, 1, what);
    std::vector<int> out(raw.size());
    for (size_t i = 0; i < raw.size(); ++i) {
      if (!(raw[i] >= 0 && raw[i] < static_cast<double>(num_vertices)))
        fail(what + ": index " + std::to_string(static_cast<long long>(raw[i])) +
             " out of range (" + std::to_string(num_vertices) + " vertices)");
      out[i] = static_cast<int>(raw[i]);
    }
    return out;
  }

  const tg::Accessor& accessor(int index, const std::string& what) const {
    if (index < 0 || static_cast<size_t>(index) >= m_.accessors.size())
      fail(what + ": accessor " + std::to_string(index) + " does not exist");
    const tg::Accessor& a = m_.accessors[static_cast<size_t>(index)];
    if (a.count > kMaxElements)
      fail(what + ": accessor " + std::to_string(index) + " count " + std::to_string(a.count) +
           " is too large");
    return a;
  }

 private:
  void read_view(int view_index, size_t offset, int type, bool normalized, int comps, size_t count,
                 double* out, const std::string& what) const {
    if (view_index < 0 || static_cast<size_t>(view_index) >= m_.bufferViews.size())
      fail(what + ": buffer view " + std::to_string(view_index) + " does not exist");
    const tg::BufferView& v = m_.bufferViews[static_cast<size_t>(view_index)];
    if (v.buffer < 0 || static_cast<size_t>(v.buffer) >= m_.buffers.size())
      fail(what + ": buffer " + std::to_string(v.buffer) + " does not exist");
    const std::vector<unsigned char>& data = m_.buffers[static_cast<size_t>(v.buffer)].data;
    if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset)
      fail(what + ": buffer view " + std::to_string(view_index) +
           " runs past the end of its buffer");
    size_t size = 0;
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_BYTE:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        size = 1;
        break;
      case TINYGLTF_COMPONENT_TYPE_SHORT:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        size = 2;
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      case TINYGLTF_COMPONENT_TYPE_FLOAT:
        size = 4;
        break;
      default:
        fail(what + ": unsupported component type " + std::to_string(type));
    }
    const size_t element = size * static_cast<size_t>(comps);
    const size_t stride = v.byteStride > 0 ? v.byteStride : element;
    if (stride < element) fail(what + ": byte stride smaller than an element");
    if (count == 0) return;
    if (offset > v.byteLength || v.byteLength - offset < element ||
        (count - 1) > (v.byteLength - offset - element) / stride)
      fail(what + ": " + std::to_string(count) + " elements run past the end of buffer view " +
           std::to_string(view_index));
    const unsigned char* base = data.data() + v.byteOffset + offset;
    for (size_t i = 0; i < count; ++i) {
      const unsigned char* e = base + i * stride;
      for (int c = 0; c < comps; ++c)
        out[i * static_cast<size_t>(comps) + static_cast<size_t>(c)] =
            component(e + static_cast<size_t>(c) * size, type, normalized);
    }
  }

  template <class T>
  static double load(const unsigned char* p) {
    T x;
    std::memcpy(&x, p, sizeof x);
    return static_cast<double>(x);
  }

  // One component as a double; normalised integers map to [0, 1] or [-1, 1] (glTF 3.11).
  static double component(const unsigned char* p, int type, bool normalized) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_BYTE:
        return normalized ? std::max(load<int8_t>(p) / 127.0, -1.0) : load<int8_t>(p);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return normalized ? load<uint8_t>(p) / 255.0 : load<uint8_t>(p);
      case TINYGLTF_COMPONENT_TYPE_SHORT:
        return normalized ? std::max(load<int16_t>(p) / 32767.0, -1.0) : load<int16_t>(p);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return normalized ? load<uint16_t>(p) / 65535.0 : load<uint16_t>(p);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        return load<uint32_t>(p);
      default:
        return load<float>(p);
    }
  }

  const tg::Model& m_;
  std::string file_;
};

Eigen::Matrix4d local_matrix(const tg::Node& n) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (n.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = n.matrix[static_cast<size_t>(4 * c + r)];
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3)
    t.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4) {
    Eigen::Quaterniond q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    if (q.norm() > 0) t.rotate(q.normalized());
  }
  if (n.scale.size() == 3) t.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
  return t.matrix();
}

struct Instance {
  int mesh;
  Eigen::Matrix4d world;
};

// Every node showing a mesh, in depth-first order from the scene's roots, with its world
// transform (identity for a skinned mesh, which glTF draws in bind pose).
std::vector<Instance> mesh_instances(const tg::Model& m, const Reader& r) {
  std::vector<int> roots;
  const int scene = m.defaultScene >= 0 ? m.defaultScene : (m.scenes.empty() ? -1 : 0);
  if (scene >= 0 && static_cast<size_t>(scene) < m.scenes.size()) {
    roots = m.scenes[static_cast<size_t>(scene)].nodes;
  } else {
    std::vector<char> child(m.nodes.size(), 0);
    for (const auto& n : m.nodes)
      for (int c : n.children)
        if (c >= 0 && static_cast<size_t>(c) < m.nodes.size()) child[static_cast<size_t>(c)] = 1;
    for (size_t i = 0; i < m.nodes.size(); ++i)
      if (!child[i]) roots.push_back(static_cast<int>(i));
  }
  std::vector<Instance> out;
  std::vector<char> seen(m.nodes.size(), 0);
  std::vector<std::pair<int, Eigen::Matrix4d>> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it)
    stack.emplace_back(*it, Eigen::Matrix4d::Identity());
  while (!stack.empty()) {
    auto [index, parent] = stack.back();
    stack.pop_back();
    if (index < 0 || static_cast<size_t>(index) >= m.nodes.size())
      r.fail("node " + std::to_string(index) + " does not exist");
    if (seen[static_cast<size_t>(index)])
      r.fail("node " + std::to_string(index) + " appears twice in the scene (a cycle)");
    seen[static_cast<size_t>(index)] = 1;
    const tg::Node& n = m.nodes[static_cast<size_t>(index)];
    const Eigen::Matrix4d world = parent * local_matrix(n);
    if (n.mesh >= 0) {
      if (static_cast<size_t>(n.mesh) >= m.meshes.size())
        r.fail("node " + std::to_string(index) + ": mesh " + std::to_string(n.mesh) +
               " does not exist");
      out.push_back({n.mesh, n.skin >= 0 ? Eigen::Matrix4d::Identity() : world});
    }
    for (auto c = n.children.rbegin(); c != n.children.rend(); ++c) stack.emplace_back(*c, world);
  }
  if (out.empty()) {  // no scene shows a mesh: take the meshes as they are
    for (size_t i = 0; i < m.meshes.size(); ++i)
      out.push_back({static_cast<int>(i), Eigen::Matrix4d::Identity()});
  }
  return out;
}

bool surface_mode(int mode) {
  return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
         mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

int primitive_vertices(const tg::Primitive& p, const Reader& r) {
  const auto it = p.attributes.find("POSITION");
  if (it == p.attributes.end() || !surface_mode(p.mode)) return 0;
  return static_cast<int>(r.accessor(it->second, "POSITION").count);
}

}  // namespace

bool is_gltf_file(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".gltf" || ext == ".glb";
}

namespace {

std::vector<GltfMeshCandidate> candidates_of(const tg::Model& m, const Reader& r,
                                             const std::vector<Instance>& instances) {
  std::vector<GltfMeshCandidate> out(m.meshes.size());
  for (size_t i = 0; i < m.meshes.size(); ++i) {
    out[i].name = m.meshes[i].name.empty() ? "mesh_" + std::to_string(i) : m.meshes[i].name;
    out[i].targets = gltf_detail::morph_target_count(m.meshes[i]);
    for (const auto& p : m.meshes[i].primitives) out[i].vertices += primitive_vertices(p, r);
  }
  for (const Instance& in : instances) ++out[static_cast<size_t>(in.mesh)].instances;
  return out;
}

}  // namespace

std::vector<GltfMeshCandidate> gltf_mesh_candidates(const fs::path& file) {
  const tg::Model m = gltf_detail::load_model(file);
  const Reader r(m, file.string());
  std::vector<GltfMeshCandidate> all = candidates_of(m, r, mesh_instances(m, r)), out;
  for (const auto& c : all)
    if (c.targets > 0) out.push_back(c);
  return out;
}

namespace {

Rig rig_from_model(const tg::Model& m, const fs::path& file, const GltfRigOptions& options) {
  const std::string f = file.string();
  gltf_detail::refuse_compression(m, f);
  const Reader r(m, f);
  if (m.meshes.empty()) r.fail("the file has no mesh");
  const std::vector<Instance> all = mesh_instances(m, r);
  const std::vector<GltfMeshCandidate> cands = candidates_of(m, r, all);

  // The main mesh: named, else the most targets (then the most vertices).
  int main = -1;
  if (!options.mesh.empty()) {
    std::string names;
    for (size_t i = 0; i < cands.size(); ++i) {
      if (cands[i].name == options.mesh) main = static_cast<int>(i);
      names += (names.empty() ? "" : ", ") + cands[i].name;
    }
    if (main < 0) r.fail("--mesh: no mesh named '" + options.mesh + "' (meshes: " + names + ")");
  } else {
    for (size_t i = 0; i < cands.size(); ++i) {
      if (cands[i].vertices == 0) continue;
      if (main < 0 || cands[i].targets > cands[static_cast<size_t>(main)].targets ||
          (cands[i].targets == cands[static_cast<size_t>(main)].targets &&
           cands[i].vertices > cands[static_cast<size_t>(main)].vertices))
        main = static_cast<int>(i);
    }
  }
  if (main < 0 || cands[static_cast<size_t>(main)].vertices == 0)
    r.fail("no mesh has triangles with positions");

  Rig rig;
  rig.name = file.stem().string();
  rig.constraint = WeightConstraint::kBox;
  const tg::Mesh& main_mesh = m.meshes[static_cast<size_t>(main)];
  const int n_targets = gltf_detail::morph_target_count(main_mesh);
  rig.target_names = gltf_detail::declared_target_names(main_mesh, n_targets);
  if (rig.target_names.empty() && n_targets > 0) {
    for (int k = 0; k < n_targets; ++k) rig.target_names.push_back("target_" + std::to_string(k));
    rig.notes.push_back("mesh '" + cands[static_cast<size_t>(main)].name +
                        "' names no targets (no extras.targetNames): called target_0..target_" +
                        std::to_string(n_targets - 1));
  }
  {  // names must be unique
    std::map<std::string, int> seen;
    for (auto& name : rig.target_names) {
      if (const int n = seen[name]++; n > 0) {
        rig.notes.push_back("target name '" + name + "' appears twice: the second is '" + name +
                            "_" + std::to_string(n + 1) + "'");
        name += "_" + std::to_string(n + 1);
      }
    }
  }
  // Other meshes whose targets all share the main mesh's names join the rig.
  std::vector<int> meshes{main};
  std::vector<std::vector<int>> column_of(m.meshes.size());  // mesh target -> rig target
  for (int k = 0; k < n_targets; ++k) column_of[static_cast<size_t>(main)].push_back(k);
  for (size_t i = 0; i < m.meshes.size(); ++i) {
    if (static_cast<int>(i) == main || cands[i].targets == 0 || cands[i].vertices == 0) continue;
    const std::vector<std::string> names =
        gltf_detail::declared_target_names(m.meshes[i], cands[i].targets);
    if (names.empty()) continue;
    std::vector<int> cols;
    for (const auto& n : names) cols.push_back(rig.target_index(n));
    if (std::find(cols.begin(), cols.end(), -1) != cols.end()) continue;
    column_of[i] = cols;
    meshes.push_back(static_cast<int>(i));
  }

  // Instances of the rig's meshes: the main mesh's first.
  std::vector<Instance> instances;
  for (int mesh : meshes) {
    const size_t before = instances.size();
    for (const Instance& in : all)
      if (in.mesh == mesh) instances.push_back(in);
    // A mesh no node shows is taken as it is.
    if (instances.size() == before) instances.push_back({mesh, Eigen::Matrix4d::Identity()});
  }
  size_t total = 0;
  for (const Instance& in : instances)
    total += static_cast<size_t>(cands[static_cast<size_t>(in.mesh)].vertices);
  if (total > kMaxVertices) r.fail(std::to_string(total) + " vertices is too many for a rig");
  if (3 * total * static_cast<size_t>(std::max(1, n_targets)) > kMaxDeltaEntries)
    r.fail(std::to_string(total) + " vertices x " + std::to_string(n_targets) +
           " targets is too large");

  rig.neutral.vertices.resize(static_cast<Eigen::Index>(total), 3);
  rig.deltas = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(total), n_targets);
  std::vector<std::array<int, 3>> triangles;
  size_t base = 0, main_vertices = 0;
  std::vector<std::string> joined;
  for (size_t ii = 0; ii < instances.size(); ++ii) {
    const Instance& in = instances[ii];
    const tg::Mesh& mesh = m.meshes[static_cast<size_t>(in.mesh)];
    const Eigen::Matrix3d linear = in.world.topLeftCorner<3, 3>();
    const Eigen::Vector3d shift = in.world.topRightCorner<3, 1>();
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const tg::Primitive& p = mesh.primitives[pi];
      const int nv = primitive_vertices(p, r);
      if (nv == 0) continue;
      const std::string what =
          "mesh '" + cands[static_cast<size_t>(in.mesh)].name + "' primitive " + std::to_string(pi);
      const std::vector<double> pos = r.floats(p.attributes.at("POSITION"), 3, what + " POSITION");
      for (int v = 0; v < nv; ++v) {
        const Eigen::Vector3d x =
            linear * Eigen::Vector3d(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]) + shift;
        rig.neutral.vertices.row(static_cast<Eigen::Index>(base) + v) = x.transpose();
      }
      for (size_t t = 0; t < p.targets.size() && t < column_of[static_cast<size_t>(in.mesh)].size();
           ++t) {
        const auto it = p.targets[t].find("POSITION");
        if (it == p.targets[t].end()) continue;
        const std::vector<double> d =
            r.floats(it->second, 3, what + " target " + std::to_string(t));
        if (d.size() != pos.size())
          r.fail(what + " target " + std::to_string(t) + ": count differs from POSITION's");
        const Eigen::Index col = column_of[static_cast<size_t>(in.mesh)][t];
        for (int v = 0; v < nv; ++v) {
          const Eigen::Vector3d x = linear * Eigen::Vector3d(d[3 * v], d[3 * v + 1], d[3 * v + 2]);
          rig.deltas.block<3, 1>(3 * (static_cast<Eigen::Index>(base) + v), col) = x;
        }
      }
      std::vector<int> idx;
      if (p.indices >= 0) {
        idx = r.indices(p.indices, static_cast<size_t>(nv), what + " indices");
      } else {
        idx.resize(static_cast<size_t>(nv));
        for (int v = 0; v < nv; ++v) idx[static_cast<size_t>(v)] = v;
      }
      // A negative determinant mirrors the mesh: flip the winding to keep it outward.
      const bool flip = linear.determinant() < 0;
      auto add = [&](int a, int b, int c) {
        if (flip) std::swap(b, c);
        triangles.push_back(
            {a + static_cast<int>(base), b + static_cast<int>(base), c + static_cast<int>(base)});
      };
      if (p.mode == TINYGLTF_MODE_TRIANGLES) {
        for (size_t i = 0; i + 2 < idx.size(); i += 3) add(idx[i], idx[i + 1], idx[i + 2]);
      } else if (p.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (size_t i = 0; i + 2 < idx.size(); ++i)
          i % 2 ? add(idx[i + 1], idx[i], idx[i + 2]) : add(idx[i], idx[i + 1], idx[i + 2]);
      } else {
        for (size_t i = 1; i + 1 < idx.size(); ++i) add(idx[0], idx[i], idx[i + 1]);
      }
      base += static_cast<size_t>(nv);
    }
    if (in.mesh == main) {
      main_vertices = base;
    } else if (std::find(joined.begin(), joined.end(), cands[static_cast<size_t>(in.mesh)].name) ==
               joined.end()) {
      joined.push_back(cands[static_cast<size_t>(in.mesh)].name);
    }
  }
  rig.neutral.vertices.conservativeResize(static_cast<Eigen::Index>(base), 3);
  rig.deltas.conservativeResize(3 * static_cast<Eigen::Index>(base), n_targets);
  rig.neutral.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  rig.neutral.polygon_offsets.assign(1, 0);
  rig.neutral.polygon_indices.clear();
  for (size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      rig.neutral.triangles(static_cast<Eigen::Index>(t), k) = triangles[t][static_cast<size_t>(k)];
      rig.neutral.polygon_indices.push_back(triangles[t][static_cast<size_t>(k)]);
    }
    rig.neutral.polygon_offsets.push_back(static_cast<int>(rig.neutral.polygon_indices.size()));
  }
  rig.gltf_meshes = meshes;
  if (!joined.empty()) {
    std::string list;
    for (const auto& j : joined) list += (list.empty() ? "" : ", ") + j;
    rig.notes.push_back("joined meshes sharing its target names: " + list + " (features see '" +
                        cands[static_cast<size_t>(main)].name + "' only)");
    rig.feature_region.resize(main_vertices);
    for (size_t i = 0; i < main_vertices; ++i) rig.feature_region[i] = static_cast<int>(i);
  }
  // A file Blendmetric wrote describes the rig it came from (rig_description.h).
  const nlohmann::json description = gltf_detail::rig_description_of(main_mesh, r.file());
  if (!description.is_null()) {
    try {
      detail::apply_rig_description(description, rig);
    } catch (const InputError& e) {
      r.fail("mesh '" + main_mesh.name + "' extras.blendmetric: " + e.what());
    }
    std::string fields;
    for (const char* f : {"constraint", "feature_region", "landmarks", "regions"})
      if (description.contains(f)) fields += (fields.empty() ? "" : ", ") + std::string(f);
    rig.notes.push_back("rig description from extras.blendmetric (written by blendmetric): " +
                        fields);
  }
  int other = 0;
  for (const auto& c : cands) other += c.targets > 0 && c.vertices > 0;
  if (other > 1 && options.mesh.empty())
    rig.notes.push_back("main mesh '" + cands[static_cast<size_t>(main)].name +
                        "' (the most targets; --mesh NAME picks another)");
  return rig;
}

}  // namespace

Rig load_gltf_rig(const fs::path& file, const GltfRigOptions& options) {
  Rig rig = rig_from_model(gltf_detail::load_model(file), file, options);
  rig.gltf_file = fs::absolute(file).string();
  return rig;
}

Rig parse_gltf_rig(const std::string& bytes, const std::string& source,
                   const GltfRigOptions& options) {
  return rig_from_model(gltf_detail::load_model_from_memory(bytes, {}, source), source, options);
}

}  // namespace blendmetric
