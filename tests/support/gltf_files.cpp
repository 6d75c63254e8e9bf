#include "support/gltf_files.h"

#include <Eigen/Geometry>
#include <cstring>
#include <map>
#include <sstream>

// The same configuration as core's (tinygltf's implementation is compiled in core).
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

namespace blendmetric::testing {
namespace {

template <class T>
int add_view(tinygltf::Model& m, const std::vector<T>& v) {
  auto& data = m.buffers[0].data;
  while (data.size() % 4) data.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = v.size() * sizeof(T);
  data.resize(data.size() + view.byteLength);
  if (!v.empty()) std::memcpy(data.data() + view.byteOffset, v.data(), view.byteLength);
  m.bufferViews.push_back(view);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

int add_accessor(tinygltf::Model& m, int view, int component, int type, size_t count,
                 bool normalized = false) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.normalized = normalized;
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

// Adds `rig` as a mesh (and its vertex map to `out`).
void add_mesh(tinygltf::Model& m, const Rig& rig, const GltfLayout& layout, GltfFile& out) {
  Eigen::Affine3d world = Eigen::Affine3d::Identity();
  world.translate(layout.translation);
  world.rotate(Eigen::AngleAxisd(layout.rotation_z, Eigen::Vector3d::UnitZ()));
  world.scale(layout.scale);
  const Eigen::Affine3d to_local = world.inverse();
  const Eigen::Matrix3d linear_to_local = to_local.linear();

  const Eigen::Index nt = rig.neutral.triangles.rows();
  std::vector<std::pair<Eigen::Index, Eigen::Index>> parts;
  if (layout.two_primitives) {
    parts = {{0, nt / 2}, {nt / 2, nt}};
  } else {
    parts = {{0, nt}};
  }
  tinygltf::Mesh mesh;
  mesh.name = layout.mesh_name;
  for (const auto& [first, last] : parts) {
    std::map<int, uint32_t> local;  // rig vertex -> primitive vertex
    std::vector<int> order;
    std::vector<uint32_t> indices;
    for (Eigen::Index t = first; t < last; ++t) {
      for (int k = 0; k < 3; ++k) {
        const int v = rig.neutral.triangles(t, k);
        auto [it, fresh] = local.try_emplace(v, static_cast<uint32_t>(order.size()));
        if (fresh) order.push_back(v);
        indices.push_back(it->second);
      }
    }
    std::vector<float> pos;
    for (int v : order) {
      const Eigen::Vector3d p = to_local * Eigen::Vector3d(rig.neutral.vertices.row(v).transpose());
      for (int c = 0; c < 3; ++c) pos.push_back(static_cast<float>(p[c]));
      out.source_vertex.push_back(v);
    }
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = add_accessor(m, add_view(m, pos), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                               TINYGLTF_TYPE_VEC3, order.size());
    prim.indices = add_accessor(m, add_view(m, indices), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                TINYGLTF_TYPE_SCALAR, indices.size());
    for (int k = 0; k < rig.num_targets(); ++k) {
      std::vector<Eigen::Vector3d> d;
      for (int v : order) d.push_back(linear_to_local * rig.deltas.block<3, 1>(3 * v, k));
      int acc;
      if (k == 0 && layout.sparse_first_target) {
        std::vector<uint32_t> rows;
        std::vector<float> values;
        for (size_t i = 0; i < d.size(); ++i) {
          if (d[i].norm() == 0) continue;
          rows.push_back(static_cast<uint32_t>(i));
          for (int c = 0; c < 3; ++c) values.push_back(static_cast<float>(d[i][c]));
        }
        acc = add_accessor(m, -1, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, d.size());
        tinygltf::Accessor& a = m.accessors[static_cast<size_t>(acc)];
        a.sparse.isSparse = true;
        a.sparse.count = static_cast<int>(rows.size());
        a.sparse.indices.bufferView = add_view(m, rows);
        a.sparse.indices.byteOffset = 0;  // tinygltf leaves these uninitialised
        a.sparse.values.byteOffset = 0;
        a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
        a.sparse.values.bufferView = add_view(m, values);
      } else if (k == 1 && layout.normalized_second_target) {
        std::vector<int16_t> q;
        for (const auto& x : d)
          for (int c = 0; c < 3; ++c)
            q.push_back(static_cast<int16_t>(std::lround(x[c] * 32767.0)));
        acc = add_accessor(m, add_view(m, q), TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_TYPE_VEC3,
                           d.size(), true);
      } else {
        std::vector<float> f;
        for (const auto& x : d)
          for (int c = 0; c < 3; ++c) f.push_back(static_cast<float>(x[c]));
        acc = add_accessor(m, add_view(m, f), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                           d.size());
      }
      prim.targets.push_back({{"POSITION", acc}});
    }
    mesh.primitives.push_back(prim);
  }
  if (layout.names) {
    std::vector<tinygltf::Value> names;
    for (const auto& n : rig.target_names) names.emplace_back(n);
    tinygltf::Value::Object extras;
    extras["targetNames"] = tinygltf::Value(names);
    mesh.extras = tinygltf::Value(extras);
  }
  m.meshes.push_back(mesh);
}

}  // namespace

GltfFile write_rig_glb(const Rig& rig, const GltfLayout& layout) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.buffers.emplace_back();
  GltfFile out;
  add_mesh(m, rig, layout, out);
  tinygltf::Node node;
  node.mesh = 0;
  node.translation = {layout.translation.x(), layout.translation.y(), layout.translation.z()};
  const Eigen::Quaterniond q(Eigen::AngleAxisd(layout.rotation_z, Eigen::Vector3d::UnitZ()));
  node.rotation = {q.x(), q.y(), q.z(), q.w()};
  node.scale = {layout.scale, layout.scale, layout.scale};
  if (layout.skinned) {
    tinygltf::Skin skin;
    skin.joints = {0};
    m.skins.push_back(skin);
    node.skin = 0;
  }
  m.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  for (const auto& [name, extra] : layout.extra_meshes) {
    GltfLayout plain;
    plain.mesh_name = name;
    GltfFile part;
    add_mesh(m, extra, plain, part);
    out.extra_source_vertex.push_back(part.source_vertex);
    tinygltf::Node n;
    n.mesh = static_cast<int>(m.meshes.size()) - 1;
    m.nodes.push_back(n);
    scene.nodes.push_back(static_cast<int>(m.nodes.size()) - 1);
  }
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  std::ostringstream bytes;
  tinygltf::TinyGLTF writer;
  writer.WriteGltfSceneToStream(&m, bytes, false, true);
  out.bytes = bytes.str();
  return out;
}

}  // namespace blendmetric::testing
