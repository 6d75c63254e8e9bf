#include "blendmetric/rig/rig_io.h"

#include "blendmetric/io/atomic_folder.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "../io/json_fields.h"
#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"
#include "blendmetric/rig/derived_targets.h"
#include "blendmetric/rig/gltf_rig.h"
#include "blendmetric/rig/sample_face.h"
#include "rig_description.h"

namespace blendmetric {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kIctFaceLast = 9408;  // ICT-FaceKit face area: vertices 0-9408

json parse_json_file(const fs::path& p) { return detail::parse_json(read_file(p), p.string()); }

// Reads the meshes in parallel (parsing dominates loading a 53-target rig). After a file
// fails, no further file is started, and the error reported is that of the first bad
// file in `files`, whichever thread met it first.
std::vector<Mesh> read_meshes(const std::vector<fs::path>& files) {
  std::vector<Mesh> meshes(files.size());
  std::vector<std::exception_ptr> errors(files.size());
  const unsigned threads = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
  std::vector<std::future<void>> jobs;
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  for (unsigned t = 0; t < threads; ++t) {
    jobs.push_back(std::async(std::launch::async, [&] {
      // A file once taken is read, whatever happens meanwhile: so when file j fails, every
      // file before it (taken before it) is read too.
      while (!failed) {
        const size_t i = next++;
        if (i >= files.size()) break;
        try {
          meshes[i] = read_mesh(files[i]);
        } catch (...) {
          errors[i] = std::current_exception();
          failed = true;
        }
      }
    }));
  }
  for (auto& j : jobs) j.get();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return meshes;
}

Rig assemble(std::string name, const fs::path& neutral_file,
             const std::vector<std::pair<std::string, fs::path>>& targets) {
  std::vector<fs::path> files{neutral_file};
  for (const auto& t : targets) files.push_back(t.second);
  std::vector<Mesh> meshes = read_meshes(files);
  Rig rig;
  rig.name = std::move(name);
  rig.neutral = std::move(meshes[0]);
  const Eigen::Index n3 = 3 * static_cast<Eigen::Index>(rig.num_vertices());
  rig.deltas.resize(n3, static_cast<Eigen::Index>(targets.size()));
  for (size_t k = 0; k < targets.size(); ++k) {
    const Mesh& m = meshes[k + 1];
    if (m.num_vertices() != rig.num_vertices()) {
      throw InputError(targets[k].second.string(), 0,
                       "target '" + targets[k].first + "' has " + std::to_string(m.num_vertices()) +
                           " vertices, the neutral has " + std::to_string(rig.num_vertices()));
    }
    const Positions d = m.vertices - rig.neutral.vertices;
    rig.deltas.col(static_cast<Eigen::Index>(k)) = Eigen::Map<const Eigen::VectorXd>(d.data(), n3);
    rig.target_names.push_back(targets[k].first);
  }
  return rig;
}

// Another ICT-FaceKit person: the neutral moved by the identity modes' deltas; the
// expression deltas stay (ICT-FaceKit adds them on top of any identity).
void apply_identity(Rig& rig, const fs::path& dir, const std::vector<double>& identity) {
  std::vector<fs::path> files;
  std::string coefficients;
  for (size_t i = 0; i < identity.size(); ++i) {
    char name[48];
    std::snprintf(name, sizeof name, "identity%03zu.obj", i);
    files.push_back(dir / name);
    if (!fs::exists(files.back()))
      throw InputError(files.back().string(), 0,
                       "identity coefficient " + std::to_string(i + 1) + " of " +
                           std::to_string(identity.size()) + " has no identity mode file");
    if (!std::isfinite(identity[i]))
      throw InputError("identity: coefficient " + std::to_string(i + 1) + " is not finite");
    char c[32];
    std::snprintf(c, sizeof c, "%s%g", i ? "," : "", identity[i]);
    coefficients += c;
  }
  const std::vector<Mesh> modes = read_meshes(files);
  const Positions generic = rig.neutral.vertices;
  for (size_t i = 0; i < modes.size(); ++i) {
    if (modes[i].num_vertices() != rig.num_vertices())
      throw InputError(files[i].string(), 0,
                       "identity mode has " + std::to_string(modes[i].num_vertices()) +
                           " vertices, the neutral has " + std::to_string(rig.num_vertices()));
    rig.neutral.vertices += identity[i] * (modes[i].vertices - generic);
  }
  rig.name = "ict-facekit (identity " + coefficients + ")";
}

std::string get_string(const json& j, const char* key, const std::string& file) {
  if (!j.contains(key) || !j[key].is_string()) detail::fail_field(file, key, "must be a string");
  return j[key].get<std::string>();
}

Rig load_rig_json_unchecked(const fs::path& file) {
  const json j = parse_json_file(file);
  const std::string f = file.string();
  detail::JsonFields top(j, f);  // the top level must be an object
  if (j.value("format", "") != "blendmetric-rig")
    detail::fail_field(f, "format", "must be \"blendmetric-rig\"");
  const fs::path dir = file.parent_path();
  Rig rig;
  if (j.contains("base")) {
    rig = load_rig(dir / get_string(j, "base", f));
  } else if (j.contains("gltf")) {
    rig = load_gltf_rig(dir / get_string(j, "gltf", f),
                        {j.contains("mesh") ? get_string(j, "mesh", f) : ""});
  } else {
    std::vector<std::pair<std::string, fs::path>> targets;
    if (!j.contains("targets") || !j["targets"].is_array()) {
      detail::fail_field(f, "targets", "must be an array of {name, file}");
    }
    for (size_t k = 0; k < j["targets"].size(); ++k) {
      const json& t = j["targets"][k];
      const std::string field = "targets[" + std::to_string(k) + "]";
      if (!t.is_object() || !t.contains("name") || !t["name"].is_string() || !t.contains("file") ||
          !t["file"].is_string()) {
        detail::fail_field(f, field, "must be {\"name\": ..., \"file\": ...}");
      }
      targets.emplace_back(t["name"].get<std::string>(), dir / t["file"].get<std::string>());
    }
    rig = assemble(j.value("name", dir.filename().string()), dir / get_string(j, "neutral", f),
                   targets);
  }
  if (j.contains("derive")) {
    std::string preset = get_string(j, "derive", f);
    if (preset.find(".json") != std::string::npos) preset = (dir / preset).string();
    rig = derive_targets(rig, load_derived_preset(preset));
  }
  if (j.contains("name") && j["name"].is_string()) rig.name = j["name"].get<std::string>();
  try {
    detail::apply_rig_description(j, rig);
  } catch (const InputError& e) {
    throw InputError(f, 0, e.what());
  }
  std::vector<std::string> names = rig.target_names;
  std::sort(names.begin(), names.end());
  for (size_t i = 1; i < names.size(); ++i) {
    if (names[i] == names[i - 1])
      throw InputError(f, 0, "duplicate target name '" + names[i] + "'");
  }
  return rig;
}

// The rig.json files being loaded on this thread, outermost first: a "base" naming one of
// them is a cycle (a rig.json that names itself, "." or two folders naming each other).
constexpr size_t kMaxBaseDepth = 16;
thread_local std::vector<fs::path> loading_chain;

// Any JSON type mismatch the field checks above did not anticipate is still bad input.
Rig load_rig_json(const fs::path& file) {
  std::error_code ec;
  const fs::path key = fs::weakly_canonical(fs::absolute(file, ec), ec);
  if (std::find(loading_chain.begin(), loading_chain.end(), key) != loading_chain.end()) {
    throw InputError(loading_chain.back().string(), 0,
                     "field 'base': the rig's bases form a cycle back to " + file.string());
  }
  if (loading_chain.size() >= kMaxBaseDepth) {
    throw InputError(file.string(), 0,
                     "field 'base': bases nested deeper than " + std::to_string(kMaxBaseDepth));
  }
  loading_chain.push_back(key);
  struct Pop {
    ~Pop() { loading_chain.pop_back(); }
  } pop;
  try {
    return load_rig_json_unchecked(file);
  } catch (const json::exception& e) {
    throw InputError(file.string(), 0, std::string("invalid field: ") + e.what());
  }
}

fs::path ict_model_dir(const fs::path& folder) {
  if (fs::exists(folder / "generic_neutral_mesh.obj")) return folder;
  return folder / "FaceXModel";
}

}  // namespace

std::vector<int> parse_vertex_set(const std::string& json_text, int num_vertices,
                                  const std::string& field) {
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::exception&) {
    throw InputError(field + ": invalid JSON");
  }
  return detail::vertex_set_from_json(j, num_vertices, field);
}

bool is_ict_facekit(const fs::path& folder) {
  return fs::exists(ict_model_dir(folder) / "generic_neutral_mesh.obj");
}

Rig load_ict_facekit(const fs::path& folder, const std::vector<double>& identity) {
  const fs::path dir = ict_model_dir(folder);
  std::vector<std::string> names;
  const fs::path index = dir / "vertex_indices.json";
  if (fs::exists(index)) {
    const json j = parse_json_file(index);
    if (j.contains("expressions") && j["expressions"].is_array()) {
      for (const auto& e : j["expressions"]) {
        if (e.is_string()) names.push_back(e.get<std::string>());
      }
    }
  }
  if (names.empty()) {  // no index: every OBJ beside the neutral that is an expression
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string stem = entry.path().stem().string();
      if (entry.path().extension() == ".obj" && stem != "generic_neutral_mesh" &&
          stem.rfind("identity", 0) != 0 && stem.rfind("PupilDilate", 0) != 0) {
        names.push_back(stem);
      }
    }
    std::sort(names.begin(), names.end());
  }
  std::vector<std::pair<std::string, fs::path>> targets;
  for (const auto& n : names) targets.emplace_back(n, dir / (n + ".obj"));
  Rig rig = assemble("ict-facekit", dir / "generic_neutral_mesh.obj", targets);
  rig.constraint = WeightConstraint::kBox;
  if (!identity.empty()) apply_identity(rig, dir, identity);
  // The lacrimal fluid, eye blend and eye occlusion meshes are ICT-FaceKit's transparent
  // overlays over the eyes (its MTL gives them no opacity); drawn opaque they hide the
  // eyes behind grey shells. The eyelashes are alpha-textured strips: drawn as solid
  // black they ring the eyes like heavy paint, so they are left out too.
  // Its MTL gives the sclera the skin's grey; the eyes read as eyes with their own colours.
  for (MeshMaterial& m : rig.neutral.materials) {
    if (m.name == "M_LacrimalFluid" || m.name == "M_EyeBlend" || m.name == "M_EyeOcclusion" ||
        m.name == "M_EyeLashes") {
      m.opacity = 0;
    }
    if (m.name == "M_ScleraLeft" || m.name == "M_ScleraRight")
      m.color = std::array<double, 3>{0.93, 0.91, 0.88};
    if (m.name == "M_IrisLeft" || m.name == "M_IrisRight")
      m.color = std::array<double, 3>{0.28, 0.20, 0.14};
  }
  const int last = std::min(kIctFaceLast, rig.num_vertices() - 1);
  rig.feature_region.resize(static_cast<size_t>(last) + 1);
  for (int i = 0; i <= last; ++i) rig.feature_region[i] = i;
  return rig;
}

namespace {

Rig load_rig_unwelded(const fs::path& path, const RigLoadOptions& options) {
  if (!options.identity.empty() && !(fs::is_directory(path) && is_ict_facekit(path)))
    throw InputError(path.string(), 0,
                     "identity coefficients need an ICT-FaceKit folder (only it has identity "
                     "modes)");
  if (path == "sample-face") return make_sample_face();
  if (!fs::exists(path)) throw InputError(path.string(), 0, "no such rig folder or file");
  if (fs::is_directory(path)) {
    if (fs::exists(path / "rig.json")) return load_rig_json(path / "rig.json");
    if (is_ict_facekit(path)) return load_ict_facekit(path, options.identity);
    throw InputError(path.string(), 0, "folder has no rig.json and is not an ICT-FaceKit folder");
  }
  if (path.extension() == ".json") return load_rig_json(path);
  if (is_gltf_file(path)) return load_gltf_rig(path, {options.mesh});
  throw InputError(path.string(), 0, "a rig is a folder, its rig.json, or a .gltf/.glb file");
}

}  // namespace

Rig load_rig(const fs::path& path, const RigLoadOptions& options) {
  Rig rig = load_rig_unwelded(path, options);
  if (rig.surface_vertex.empty()) weld_seams(rig);
  return rig;
}

void save_rig(const Rig& rig, const fs::path& folder) {
  write_folder_atomically(folder, [&](const fs::path& temp) {
    json j;
    j["format"] = "blendmetric-rig";
    j["version"] = 1;
    j["name"] = rig.name;
    j["neutral"] = "neutral.obj";
    write_obj(temp / "neutral.obj", rig.neutral);
    json targets = json::array();
    for (int k = 0; k < rig.num_targets(); ++k) {
      Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
      w[k] = 1.0;
      const std::string file = rig.target_names[k] + ".obj";
      write_obj(temp / file, rig.neutral, blend(rig, w));
      targets.push_back({{"name", rig.target_names[k]}, {"file", file}});
    }
    j["targets"] = targets;
    j.update(detail::rig_description(rig));
    std::ofstream out(temp / "rig.json");
    out << j.dump(2) << "\n";
    out.close();
    if (!out) throw InputError((temp / "rig.json").string(), 0, "write failed");
  });
}

}  // namespace blendmetric
