// tinygltf as core uses it: no image decoding or encoding (a rig needs geometry only;
// images in a file are kept as they are when it is written back), nlohmann-json.
#pragma once

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace blendmetric::gltf_detail {

// Loads a .gltf or .glb (told apart by the GLB magic, not the extension). Throws
// InputError naming the file, with tinygltf's message on one line.
tinygltf::Model load_model(const std::filesystem::path& file);
// The same from bytes; external buffers are read only from regular files inside `folder`
// (empty `folder`: none at all).
tinygltf::Model load_model_from_memory(const std::string& bytes,
                                       const std::filesystem::path& folder,
                                       const std::string& source);

// Morph targets of a mesh (the most of any primitive).
int morph_target_count(const tinygltf::Mesh& mesh);
// extras.targetNames of the mesh (or of its first primitive) when it names all `count`
// targets with strings; else empty.
std::vector<std::string> declared_target_names(const tinygltf::Mesh& mesh, int count);

// The rig description (rig_description.h) Blendmetric writes into a new glTF file, as
// mesh.extras.blendmetric = {"version": 1, "constraint": ..., ...}: the value to write,
// and the description a mesh holds (null when it has none). Throws InputError naming
// `source` and the mesh for a malformed one.
tinygltf::Value rig_description_value(const nlohmann::json& description);
nlohmann::json rig_description_of(const tinygltf::Mesh& mesh, const std::string& source);

// Refuses meshes compressed with extensions blendmetric does not decode.
void refuse_compression(const tinygltf::Model& model, const std::string& file);

}  // namespace blendmetric::gltf_detail
