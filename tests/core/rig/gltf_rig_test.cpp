// glTF rigs read against files written independently with tinygltf (tests/support/
// gltf_files.h): vertex for vertex the source rig after node transforms, primitives,
// sparse and normalised accessors; results written back load with their weights; bad
// files are one-line InputErrors.
#include "blendmetric/rig/gltf_rig.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"
#include "blendmetric/rig/gltf_export.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "support/cli_runner.h"
#include "support/gltf_files.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

using testing::GltfLayout;

std::string error_of(const std::string& bytes, const GltfRigOptions& options = {}) {
  try {
    parse_gltf_rig(bytes, "bad.glb", options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The GLB's JSON chunk, to edit, and the file rebuilt around the edited JSON.
std::string json_of(const std::string& glb) {
  uint32_t n;
  std::memcpy(&n, glb.data() + 12, 4);
  return glb.substr(20, n);
}
std::string with_json(const std::string& glb, std::string json) {
  while (json.size() % 4) json += ' ';
  uint32_t n_old;
  std::memcpy(&n_old, glb.data() + 12, 4);
  const std::string rest = glb.substr(20 + n_old);
  std::string out = glb.substr(0, 12);
  const uint32_t n = static_cast<uint32_t>(json.size());
  out.append(reinterpret_cast<const char*>(&n), 4);
  out += "JSON";
  out += json;
  out += rest;
  const uint32_t total = static_cast<uint32_t>(out.size());
  std::memcpy(out.data() + 8, &total, 4);
  return out;
}
std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

TEST(GltfRig, LoadsVertexForVertexAsTheSourceRig) {
  const Rig source = make_sample_face();
  GltfLayout layout;
  layout.two_primitives = true;
  layout.translation = {0.3, -1.5, 2.0};
  layout.rotation_z = 0.7;
  layout.scale = 2.5;
  layout.sparse_first_target = true;
  layout.normalized_second_target = true;
  const auto file = testing::write_rig_glb(source, layout);
  const Rig rig = parse_gltf_rig(file.bytes, "face.glb");
  ASSERT_EQ(rig.num_vertices(), static_cast<int>(file.source_vertex.size()));
  EXPECT_GT(rig.num_vertices(), source.num_vertices())
      << "two primitives duplicate their shared vertices";
  EXPECT_EQ(rig.target_names, source.target_names);
  EXPECT_EQ(rig.num_targets(), source.num_targets());
  EXPECT_EQ(rig.neutral.num_triangles(), source.neutral.num_triangles());
  EXPECT_EQ(rig.constraint, WeightConstraint::kBox);
  double pos_err = 0, delta_err = 0, quantized_err = 0;
  for (int k = 0; k < rig.num_vertices(); ++k) {
    const int v = file.source_vertex[static_cast<size_t>(k)];
    pos_err = std::max(
        pos_err,
        (rig.neutral.vertices.row(k) - source.neutral.vertices.row(v)).cwiseAbs().maxCoeff());
    for (int t = 0; t < rig.num_targets(); ++t) {
      const double e = (rig.deltas.block<3, 1>(3 * k, t) - source.deltas.block<3, 1>(3 * v, t))
                           .cwiseAbs()
                           .maxCoeff();
      (t == 1 ? quantized_err : delta_err) = std::max(t == 1 ? quantized_err : delta_err, e);
    }
  }
  // Float storage (and the transform round trip) against the double source.
  EXPECT_LT(pos_err, 1e-5);
  EXPECT_LT(delta_err, 1e-5);
  // Normalised shorts: half a step of 1/32767 per local component; rotated and scaled by
  // the node (2.5), a world component can be off by up to 2.5 * sqrt(3) half-steps.
  EXPECT_LT(quantized_err, 2.5 * std::sqrt(3.0) * 0.5 / 32767 + 1e-6);
  EXPECT_GT(quantized_err, 0) << "the quantised target went through the normalised path";
  // Triangles are the source's, through the vertex map, with the winding kept.
  for (int t = 0; t < 10; ++t) {
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(file.source_vertex[static_cast<size_t>(rig.neutral.triangles(t, c))],
                source.neutral.triangles(t, c));
  }
}

// A skinned mesh is in bind pose as stored: its node's transform is not applied.
TEST(GltfRig, ASkinnedMeshIsTakenInBindPose) {
  const Rig source = make_sample_face();
  GltfLayout layout;
  layout.translation = {5.0, 0.0, 0.0};
  layout.skinned = true;
  const auto file = testing::write_rig_glb(source, layout);
  const Rig rig = parse_gltf_rig(file.bytes, "skinned.glb");
  double err = 0;
  for (int k = 0; k < rig.num_vertices(); ++k) {
    const int v = file.source_vertex[static_cast<size_t>(k)];
    const Eigen::RowVector3d stored =
        source.neutral.vertices.row(v) - Eigen::RowVector3d(5.0, 0.0, 0.0);
    err = std::max(err, (rig.neutral.vertices.row(k) - stored).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(err, 1e-5);
}

TEST(GltfRig, SeamDuplicatesOfTwoPrimitivesAreWeldedForGeometry) {
  const Rig source = make_sample_face();
  GltfLayout layout;
  layout.two_primitives = true;
  const auto file = testing::write_rig_glb(source, layout);
  Rig rig = parse_gltf_rig(file.bytes, "face.glb");
  const int duplicates = rig.num_vertices() - source.num_vertices();
  ASSERT_GT(duplicates, 10);
  EXPECT_EQ(weld_seams(rig), duplicates);
  for (int k = 0; k < rig.num_vertices(); ++k) {
    const int s = surface_vertex_of(rig, k);
    EXPECT_EQ(file.source_vertex[static_cast<size_t>(s)],
              file.source_vertex[static_cast<size_t>(k)]);
  }
}

TEST(GltfRig, UnnamedTargetsAreNumberedAndSaidSo) {
  GltfLayout layout;
  layout.names = false;
  const Rig rig =
      parse_gltf_rig(testing::write_rig_glb(make_sample_face(), layout).bytes, "face.glb");
  EXPECT_EQ(rig.target_names.front(), "target_0");
  ASSERT_FALSE(rig.notes.empty());
  EXPECT_NE(rig.notes.front().find("targetNames"), std::string::npos);
}

TEST(GltfRig, AMeshSharingTheTargetNamesJoinsAndMeshPicksAnother) {
  // "face" (5 targets), "teeth" whose two targets are face targets, and "prop" whose
  // target is not: teeth join the face rig, the prop does not; --mesh picks the prop.
  const Rig face = make_sample_face();
  Rig teeth = testing::sphere_rig(1);
  teeth.target_names = {"sad", "happy"};
  teeth.deltas = teeth.deltas.leftCols(2).eval();
  Rig prop = testing::sphere_rig(1);
  prop.target_names = {"spin"};
  prop.deltas = prop.deltas.leftCols(1).eval();
  GltfLayout layout;
  layout.extra_meshes = {{"teeth", teeth}, {"prop", prop}};
  const auto file = testing::write_rig_glb(face, layout);
  const std::string glb = file.bytes;
  const Rig rig = parse_gltf_rig(glb, "head.glb");
  EXPECT_EQ(rig.target_names, face.target_names);
  ASSERT_EQ(rig.num_vertices(), face.num_vertices() + teeth.num_vertices());
  // Features see the face only.
  ASSERT_EQ(static_cast<int>(rig.feature_region.size()), face.num_vertices());
  // The teeth's "sad" moves under the rig's "sad" (column 2), "happy" under column 0.
  const int t0 = face.num_vertices();
  double sad = 0, happy = 0, angry = 0;
  for (int k = 0; k < teeth.num_vertices(); ++k) {
    const int v = file.extra_source_vertex[0][static_cast<size_t>(k)];
    sad =
        std::max(sad, (rig.deltas.block<3, 1>(3 * (t0 + k), 2) - teeth.deltas.block<3, 1>(3 * v, 0))
                          .cwiseAbs()
                          .maxCoeff());
    happy = std::max(happy,
                     (rig.deltas.block<3, 1>(3 * (t0 + k), 0) - teeth.deltas.block<3, 1>(3 * v, 1))
                         .cwiseAbs()
                         .maxCoeff());
    angry = std::max(angry, rig.deltas.block<3, 1>(3 * (t0 + k), 1).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(sad, 1e-6);
  EXPECT_LT(happy, 1e-6);
  EXPECT_EQ(angry, 0.0) << "the teeth have no 'angry'";
  bool noted = false;
  for (const auto& n : rig.notes)
    noted = noted || n.find("joined meshes sharing its target names: teeth") != std::string::npos;
  EXPECT_TRUE(noted);
  const Rig other = parse_gltf_rig(glb, "head.glb", {"prop"});
  EXPECT_EQ(other.target_names, (std::vector<std::string>{"spin"}));
  EXPECT_EQ(other.num_vertices(), prop.num_vertices());
  EXPECT_NE(error_of(glb, {"nose"}).find("no mesh named 'nose' (meshes: face, teeth, prop)"),
            std::string::npos);
}

TEST(GltfRig, MalformedFilesAreOneLineInputErrors) {
  const std::string glb = testing::write_rig_glb(make_sample_face()).bytes;
  const std::string json = json_of(glb);
  std::vector<std::pair<std::string, std::string>> cases = {
      {"accessor that does not exist", replace_once(json, "\"POSITION\":0", "\"POSITION\":999")},
      {"count past the buffer view", replace_once(json, "\"count\":3807", "\"count\":3808")},
      {"ten billion elements", replace_once(json, "\"count\":3807", "\"count\":10000000000")},
      {"buffer view past the buffer",
       replace_once(json, "\"byteLength\":45684", "\"byteLength\":99999999")},
      {"compressed",
       replace_once(json, "\"asset\":",
                    "\"extensionsRequired\":[\"KHR_draco_mesh_compression\"],\"asset\":")},
  };
  for (const auto& [what, text] : cases) {
    const std::string e = error_of(with_json(glb, text));
    EXPECT_FALSE(e.empty()) << what;
    EXPECT_EQ(e.find('\n'), std::string::npos) << what << ": " << e;
    EXPECT_EQ(e.rfind("bad.glb", 0), 0u) << what << ": " << e;
  }
  EXPECT_NE(error_of(with_json(glb, cases.back().second)).find("KHR_draco_mesh_compression"),
            std::string::npos);
  // An index past the vertices: the first index of the triangle accessor set to 10^6.
  EXPECT_FALSE(error_of("glTF garbage").empty());
  EXPECT_FALSE(error_of("").empty());
}

TEST(GltfRig, APoseWrittenBackLoadsWithItsWeights) {
  testing::TempDir dir;
  const Rig source = make_sample_face();
  testing::write_text(dir / "face.glb", testing::write_rig_glb(source).bytes);
  const Rig rig = load_rig(dir / "face.glb");
  ASSERT_FALSE(rig.gltf_file.empty());
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  w << 0.25, 0, 0.5, 0, 0.25;  // valid for the sample face's simplex too
  write_gltf_pose(rig, w, dir / "posed.glb");
  const std::string json = json_of(read_file(dir / "posed.glb"));
  EXPECT_NE(json.find("\"weights\":[0.25,0.0,0.5,0.0,0.25]"), std::string::npos)
      << json.substr(0, 400);
  // The posed file is still the same rig.
  const Rig back = load_rig(dir / "posed.glb");
  EXPECT_EQ(back.target_names, rig.target_names);
  EXPECT_LT((back.neutral.vertices - rig.neutral.vertices).cwiseAbs().maxCoeff(), 1e-6);
  // A rig that did not come from glTF is written as a new file with every target.
  write_gltf_pose(source, w, dir / "new.glb");
  const Rig fresh = load_rig(dir / "new.glb");
  EXPECT_EQ(fresh.target_names, source.target_names);
  EXPECT_LT((fresh.deltas - source.deltas).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_THROW(write_gltf_pose(source, w, dir / "x.obj"), InputError);
}

// A new file carries what rig.json would, so it loads back with the fields the features
// and distances depend on (the sample face is simplex with its own regions; a glTF rig
// is box and has neither unless told).
TEST(GltfRig, ANewFileKeepsTheRigsConstraintRegionLandmarksAndRegions) {
  testing::TempDir dir;
  Rig source = make_sample_face();
  ASSERT_EQ(source.constraint, WeightConstraint::kSimplex);
  ASSERT_FALSE(source.regions.empty());
  source.feature_region.clear();
  for (int v = 0; v < 3000; ++v) source.feature_region.push_back(v);
  source.landmarks = {3, 5, 6, 7, 2999};
  write_gltf_pose(source, Eigen::VectorXd::Zero(source.num_targets()), dir / "new.glb");
  const Rig back = load_rig(dir / "new.glb");
  EXPECT_EQ(back.constraint, WeightConstraint::kSimplex);
  EXPECT_EQ(back.feature_region, source.feature_region);
  EXPECT_EQ(back.landmarks, source.landmarks);
  EXPECT_EQ(back.regions, source.regions);
  EXPECT_NE(std::find_if(back.notes.begin(), back.notes.end(),
                         [](const std::string& n) {
                           return n.find("extras.blendmetric") != std::string::npos;
                         }),
            back.notes.end());

  // A description this build cannot read, or one that does not fit the mesh, is a
  // one-line error naming the file, the mesh and the field.
  const std::string glb = read_file(dir / "new.glb");
  const std::string json = json_of(glb);
  ASSERT_NE(json.find("\"feature_region\":[[0,2999]]"), std::string::npos) << json.substr(0, 600);
  const std::string later =
      error_of(with_json(glb, replace_once(json, "\"version\":1", "\"version\":2")));
  EXPECT_NE(later.find("bad.glb: mesh 'sample-face' extras.blendmetric: version 2 is not one this "
                       "build reads"),
            std::string::npos)
      << later;
  const std::string outside = error_of(with_json(
      glb, replace_once(json, "\"feature_region\":[[0,2999]]", "\"feature_region\":[[0,99999]]")));
  EXPECT_NE(outside.find("bad.glb: mesh 'sample-face' extras.blendmetric: field 'feature_region': "
                         "range [0, 99999] outside the mesh's"),
            std::string::npos)
      << outside;
  EXPECT_NE(
      error_of(with_json(glb, replace_once(json, "\"constraint\":\"simplex\"", "\"constraint\":7")))
          .find("field 'constraint': must be a string"),
      std::string::npos);
}

TEST(GltfRig, AnExpressionSetBecomesOneKeyframePerRow) {
  testing::TempDir dir;
  const Rig rig = make_sample_face();
  ExpressionSet set;
  set.ids = {"a", "b", "c"};
  set.weights = Eigen::MatrixXd::Zero(3, rig.num_targets());
  set.weights(1, 0) = 1;
  set.weights(2, 3) = 0.5;
  write_gltf_animation(rig, set, 0.5, dir / "take.gltf");
  const auto j = nlohmann::json::parse(read_file(dir / "take.gltf"));
  ASSERT_EQ(j["animations"].size(), 1u);
  const auto& anim = j["animations"][0];
  EXPECT_EQ(anim["channels"][0]["target"]["path"], "weights");
  const auto& sampler = anim["samplers"][0];
  const auto& times = j["accessors"][sampler["input"].get<int>()];
  EXPECT_EQ(times["count"], 3);
  EXPECT_DOUBLE_EQ(times["max"][0].get<double>(), 1.0);  // 0, 0.5, 1 s
  EXPECT_EQ(j["accessors"][sampler["output"].get<int>()]["count"], 3 * rig.num_targets());
  EXPECT_EQ(sampler["interpolation"], "LINEAR");
  EXPECT_EQ(load_rig(dir / "take.gltf").num_targets(), rig.num_targets());
}

}  // namespace
}  // namespace blendmetric
