// The one translation unit that compiles tinygltf's implementation, and the loading
// shared by the glTF reader and writer.
#define TINYGLTF_IMPLEMENTATION
#include "tinygltf_config.h"

#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"

#include <algorithm>
#include <limits>

namespace blendmetric::gltf_detail {
namespace {

std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ';';
  }
  return s;
}

// Images are kept as the file has them; a rig needs no pixels.
bool keep_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

// External buffers are read only from regular files inside the glTF's own folder (no
// absolute paths, no "..", no devices): a file must not make us read /dev/zero or
// another user's files.
struct Sandbox {
  std::filesystem::path root;  // canonical; empty: no external files at all
};

bool inside(const Sandbox& box, const std::string& path, std::filesystem::path* out) {
  if (box.root.empty()) return false;
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::weakly_canonical(path, ec);
  if (ec) return false;
  const auto rel = p.lexically_relative(box.root);
  if (rel.empty() || *rel.begin() == "..") return false;
  if (!std::filesystem::is_regular_file(p, ec)) return false;
  *out = p;
  return true;
}

bool sandbox_exists(const std::string& path, void* user) {
  std::filesystem::path p;
  return inside(*static_cast<Sandbox*>(user), path, &p);
}

std::string sandbox_expand(const std::string& path, void*) { return path; }

bool sandbox_read(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                  void* user) {
  std::filesystem::path p;
  if (!inside(*static_cast<Sandbox*>(user), path, &p)) {
    if (err) *err += "external file '" + path + "' is not a file in the glTF's folder. ";
    return false;
  }
  try {
    const std::string bytes = read_file(p);
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const std::exception& e) {
    if (err) *err += e.what();
    return false;
  }
}

bool sandbox_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing external files is not allowed. ";
  return false;
}

}  // namespace

tinygltf::Model load_model(const std::filesystem::path& file) {
  return load_model_from_memory(
      read_file(file), file.parent_path().empty() ? "." : file.parent_path(), file.string());
}

tinygltf::Model load_model_from_memory(const std::string& bytes,
                                       const std::filesystem::path& folder,
                                       const std::string& source) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_image, nullptr);
  Sandbox box;
  std::error_code ec;
  if (!folder.empty()) {
    box.root = std::filesystem::weakly_canonical(folder, ec);
    if (ec) box.root.clear();
  }
  if (bytes.size() > std::numeric_limits<unsigned int>::max())
    throw InputError(source, 0, "too large for a glTF file");
  loader.SetFsCallbacks({sandbox_exists, sandbox_expand, sandbox_read, sandbox_write, &box});
  tinygltf::Model model;
  std::string err, warn;
  const std::string base = box.root.string();
  const std::filesystem::path file = source;
  const bool glb = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
  const bool ok =
      glb ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                        reinterpret_cast<const unsigned char*>(bytes.data()),
                                        static_cast<unsigned int>(bytes.size()), base)
          : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                       static_cast<unsigned int>(bytes.size()), base);
  if (!ok) {
    throw InputError(file.string(), 0,
                     "not a readable glTF 2.0 file: " + one_line(err.empty() ? warn : err));
  }
  return model;
}

int morph_target_count(const tinygltf::Mesh& mesh) {
  size_t n = 0;
  for (const auto& p : mesh.primitives) n = std::max(n, p.targets.size());
  return static_cast<int>(n);
}

// extras.targetNames of the mesh (or of its first primitive), when it names every target.
std::vector<std::string> declared_target_names(const tinygltf::Mesh& mesh, int count) {
  for (const tinygltf::Value* extras :
       {&mesh.extras, mesh.primitives.empty() ? nullptr : &mesh.primitives[0].extras}) {
    if (!extras || !extras->IsObject() || !extras->Has("targetNames")) continue;
    const tinygltf::Value& names = extras->Get("targetNames");
    if (!names.IsArray() || static_cast<int>(names.ArrayLen()) != count) continue;
    std::vector<std::string> out;
    for (size_t k = 0; k < names.ArrayLen(); ++k) {
      if (!names.Get(static_cast<int>(k)).IsString()) break;
      out.push_back(names.Get(static_cast<int>(k)).Get<std::string>());
    }
    if (static_cast<int>(out.size()) == count) return out;
  }
  return {};
}

namespace {

constexpr int kDescriptionVersion = 1;
constexpr int kMaxDescriptionDepth = 8;  // the description nests 4 deep; a file may nest more

tinygltf::Value value_of(const nlohmann::json& j) {
  if (j.is_object()) {
    tinygltf::Value::Object o;
    for (const auto& [key, item] : j.items()) o[key] = value_of(item);
    return tinygltf::Value(std::move(o));
  }
  if (j.is_array()) {
    tinygltf::Value::Array a;
    for (const auto& item : j) a.push_back(value_of(item));
    return tinygltf::Value(std::move(a));
  }
  if (j.is_string()) return tinygltf::Value(j.get<std::string>());
  if (j.is_boolean()) return tinygltf::Value(j.get<bool>());
  if (j.is_number_integer()) return tinygltf::Value(j.get<int>());
  if (j.is_number()) return tinygltf::Value(j.get<double>());
  return tinygltf::Value();
}

nlohmann::json json_of(const tinygltf::Value& v, int depth, const std::string& where) {
  if (depth > kMaxDescriptionDepth) throw InputError(where + ": nested too deeply");
  if (v.IsObject()) {
    nlohmann::json o = nlohmann::json::object();
    for (const std::string& key : v.Keys()) o[key] = json_of(v.Get(key), depth + 1, where);
    return o;
  }
  if (v.IsArray()) {
    nlohmann::json a = nlohmann::json::array();
    for (size_t i = 0; i < v.ArrayLen(); ++i)
      a.push_back(json_of(v.Get(static_cast<int>(i)), depth + 1, where));
    return a;
  }
  if (v.IsString()) return v.Get<std::string>();
  if (v.IsBool()) return v.Get<bool>();
  if (v.IsInt()) return v.Get<int>();
  if (v.IsReal()) return v.Get<double>();
  return nullptr;
}

}  // namespace

tinygltf::Value rig_description_value(const nlohmann::json& description) {
  nlohmann::json j = description;
  j["version"] = kDescriptionVersion;
  return value_of(j);
}

nlohmann::json rig_description_of(const tinygltf::Mesh& mesh, const std::string& source) {
  if (!mesh.extras.IsObject() || !mesh.extras.Has("blendmetric")) return nullptr;
  const std::string where = "mesh '" + mesh.name + "' extras.blendmetric";
  const nlohmann::json j = json_of(mesh.extras.Get("blendmetric"), 0, source + ": " + where);
  if (!j.is_object() || !j.contains("version") || !j["version"].is_number_integer())
    throw InputError(source, 0, where + ": must be an object with an integer 'version'");
  if (j["version"].get<long>() != kDescriptionVersion) {
    throw InputError(source, 0,
                     where + ": version " + std::to_string(j["version"].get<long>()) +
                         " is not one this build reads (1)");
  }
  return j;
}

void refuse_compression(const tinygltf::Model& model, const std::string& file) {
  for (const char* ext :
       {"KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_meshopt_compression"}) {
    bool used = false;
    for (const auto& e : model.extensionsRequired) used = used || e == ext;
    for (const auto& e : model.extensionsUsed) used = used || e == ext;
    if (used) {
      throw InputError(file, 0,
                       std::string("meshes are compressed with ") + ext +
                           ", which blendmetric does not decode; export without compression "
                           "(Blender: glTF export > Data > Compression off) or decompress "
                           "with `gltf-transform copy`");
    }
  }
}

}  // namespace blendmetric::gltf_detail
