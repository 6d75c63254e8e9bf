#include "blendmetric/rig/gltf_export.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <limits>
#include <sstream>

#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/input_error.h"
#include "rig_description.h"
#include "tinygltf_config.h"

namespace blendmetric {
namespace fs = std::filesystem;
namespace tg = tinygltf;

namespace {

// Appends `values` (floats) to buffer 0 as a new buffer view and accessor; returns the
// accessor. min/max are set (glTF requires them on POSITION and animation inputs).
int add_float_accessor(tg::Model& m, const std::vector<float>& values, int type, int comps,
                       int target = 0) {
  if (m.buffers.empty()) m.buffers.emplace_back();
  std::vector<unsigned char>& data = m.buffers[0].data;
  while (data.size() % 4) data.push_back(0);
  tg::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = values.size() * sizeof(float);
  if (target) view.target = target;
  data.resize(data.size() + view.byteLength);
  std::memcpy(data.data() + view.byteOffset, values.data(), view.byteLength);
  m.bufferViews.push_back(view);
  tg::Accessor a;
  a.bufferView = static_cast<int>(m.bufferViews.size()) - 1;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = values.size() / static_cast<size_t>(comps);
  a.minValues.assign(static_cast<size_t>(comps), std::numeric_limits<double>::infinity());
  a.maxValues.assign(static_cast<size_t>(comps), -std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < values.size(); ++i) {
    const size_t c = i % static_cast<size_t>(comps);
    a.minValues[c] = std::min(a.minValues[c], static_cast<double>(values[i]));
    a.maxValues[c] = std::max(a.maxValues[c], static_cast<double>(values[i]));
  }
  if (a.count == 0) a.minValues.clear(), a.maxValues.clear();
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

// A new glTF holding the rig: one mesh, one node, one scene.
tg::Model model_of(const Rig& rig) {
  tg::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "blendmetric";
  std::vector<float> pos(static_cast<size_t>(3 * rig.num_vertices()));
  for (int v = 0; v < rig.num_vertices(); ++v)
    for (int c = 0; c < 3; ++c)
      pos[static_cast<size_t>(3 * v + c)] = static_cast<float>(rig.neutral.vertices(v, c));
  tg::Primitive p;
  p.mode = TINYGLTF_MODE_TRIANGLES;
  p.attributes["POSITION"] =
      add_float_accessor(m, pos, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER);
  {
    std::vector<unsigned char>& data = m.buffers[0].data;
    tg::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = static_cast<size_t>(3 * rig.neutral.num_triangles()) * sizeof(uint32_t);
    view.target = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
    data.resize(data.size() + view.byteLength);
    for (int t = 0; t < rig.neutral.num_triangles(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t i = static_cast<uint32_t>(rig.neutral.triangles(t, k));
        std::memcpy(
            data.data() + view.byteOffset + sizeof(uint32_t) * static_cast<size_t>(3 * t + k), &i,
            sizeof i);
      }
    }
    m.bufferViews.push_back(view);
    tg::Accessor a;
    a.bufferView = static_cast<int>(m.bufferViews.size()) - 1;
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = static_cast<size_t>(3 * rig.neutral.num_triangles());
    m.accessors.push_back(a);
    p.indices = static_cast<int>(m.accessors.size()) - 1;
  }
  tg::Mesh mesh;
  mesh.name = rig.name;
  std::vector<tg::Value> names;
  for (int k = 0; k < rig.num_targets(); ++k) {
    std::vector<float> d(pos.size());
    for (size_t i = 0; i < d.size(); ++i)
      d[i] = static_cast<float>(rig.deltas(static_cast<Eigen::Index>(i), k));
    p.targets.push_back({{"POSITION", add_float_accessor(m, d, TINYGLTF_TYPE_VEC3, 3,
                                                         TINYGLTF_TARGET_ARRAY_BUFFER)}});
    names.emplace_back(rig.target_names[static_cast<size_t>(k)]);
  }
  mesh.primitives.push_back(p);
  tg::Value::Object extras;
  extras["targetNames"] = tg::Value(names);
  // So that the file loads back as this rig (constraint, feature region, regions).
  extras["blendmetric"] = gltf_detail::rig_description_value(detail::rig_description(rig));
  mesh.extras = tg::Value(extras);
  m.meshes.push_back(mesh);
  tg::Node node;
  node.mesh = 0;
  node.name = rig.name;
  m.nodes.push_back(node);
  tg::Scene scene;
  scene.nodes.push_back(0);
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  return m;
}

// The model to write and, per rig mesh, its targets' rig indices (-1: not in the rig).
struct Target {
  tg::Model model;
  std::vector<std::pair<int, std::vector<int>>> meshes;  // mesh index, rig target per mesh target
};

Target target_of(const Rig& rig) {
  Target t;
  if (rig.gltf_file.empty()) {
    t.model = model_of(rig);
    std::vector<int> all(static_cast<size_t>(rig.num_targets()));
    for (int k = 0; k < rig.num_targets(); ++k) all[static_cast<size_t>(k)] = k;
    t.meshes.emplace_back(0, all);
    return t;
  }
  t.model = gltf_detail::load_model(rig.gltf_file);
  for (size_t i = 0; i < rig.gltf_meshes.size(); ++i) {
    const int mi = rig.gltf_meshes[i];
    if (mi < 0 || static_cast<size_t>(mi) >= t.model.meshes.size())
      throw InputError(rig.gltf_file, 0, "the file changed since the rig was loaded");
    const tg::Mesh& mesh = t.model.meshes[static_cast<size_t>(mi)];
    const int count = gltf_detail::morph_target_count(mesh);
    std::vector<std::string> names = gltf_detail::declared_target_names(mesh, count);
    std::vector<int> cols(static_cast<size_t>(count), -1);
    for (int k = 0; k < count; ++k) {
      // The main mesh may have had no names (target_<k>): by position then.
      cols[static_cast<size_t>(k)] = names.empty()
                                         ? (i == 0 && k < rig.num_targets() ? k : -1)
                                         : rig.target_index(names[static_cast<size_t>(k)]);
    }
    t.meshes.emplace_back(mi, cols);
  }
  return t;
}

std::vector<double> mesh_weights(const std::vector<int>& cols, const Eigen::VectorXd& w) {
  std::vector<double> out(cols.size(), 0.0);
  for (size_t k = 0; k < cols.size(); ++k)
    if (cols[k] >= 0) out[k] = w[cols[k]];
  return out;
}

void save(const tg::Model& model, const fs::path& out) {
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".glb" && ext != ".gltf")
    throw InputError(out.string(), 0, "a glTF output ends in .glb or .gltf");
  std::ostringstream buffer;
  tg::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, buffer, ext == ".gltf", ext == ".glb"))
    throw InputError(out.string(), 0, "could not write the glTF file");
  const std::string bytes = buffer.str();
  write_file_atomically(out, [&](std::ostream& o) { o << bytes; });
}

}  // namespace

void write_gltf_pose(const Rig& rig, const Eigen::VectorXd& weights, const fs::path& out) {
  check_weights(rig, weights, "weights");
  Target t = target_of(rig);
  for (const auto& [mi, cols] : t.meshes)
    t.model.meshes[static_cast<size_t>(mi)].weights = mesh_weights(cols, weights);
  save(t.model, out);
}

void write_gltf_animation(const Rig& rig, const ExpressionSet& set, double seconds_per_row,
                          const fs::path& out) {
  if (set.size() == 0) throw InputError(out.string(), 0, "no expressions to animate");
  if (!(seconds_per_row > 0)) throw InputError("--seconds-per-row must be > 0");
  Target t = target_of(rig);
  std::vector<float> times(static_cast<size_t>(set.size()));
  for (int r = 0; r < set.size(); ++r)
    times[static_cast<size_t>(r)] = static_cast<float>(r * seconds_per_row);
  const int input = add_float_accessor(t.model, times, TINYGLTF_TYPE_SCALAR, 1);
  tg::Animation anim;
  anim.name = "expressions";
  for (const auto& [mi, cols] : t.meshes) {
    t.model.meshes[static_cast<size_t>(mi)].weights =
        mesh_weights(cols, set.weights.row(0).transpose());
    std::vector<float> values;
    values.reserve(static_cast<size_t>(set.size()) * cols.size());
    for (int r = 0; r < set.size(); ++r) {
      for (double w : mesh_weights(cols, set.weights.row(r).transpose()))
        values.push_back(static_cast<float>(w));
    }
    const int output = add_float_accessor(t.model, values, TINYGLTF_TYPE_SCALAR, 1);
    tg::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = output;
    sampler.interpolation = "LINEAR";
    const int s = static_cast<int>(anim.samplers.size());
    anim.samplers.push_back(sampler);
    for (size_t n = 0; n < t.model.nodes.size(); ++n) {
      if (t.model.nodes[n].mesh != mi) continue;
      tg::AnimationChannel ch;
      ch.sampler = s;
      ch.target_node = static_cast<int>(n);
      ch.target_path = "weights";
      anim.channels.push_back(ch);
    }
  }
  t.model.animations.push_back(anim);
  save(t.model, out);
}

}  // namespace blendmetric
