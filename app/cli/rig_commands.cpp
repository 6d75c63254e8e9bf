// sample-face, info, blend, animate.
#include <iostream>
#include <memory>

#include "blendmetric/features/landmarks.h"
#include "blendmetric/geometry/mesh_defects.h"
#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/geometry/vertex_welding.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/rig/gltf_export.h"
#include "blendmetric/rig/gltf_rig.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "cli_common.h"

namespace blendmetric::cli {

void register_rig_commands(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand("sample-face",
                                   "Write the built-in procedural sample face as a rig folder");
    auto out = std::make_shared<std::string>();
    cmd->add_option("-o,--output", *out, "Output rig folder (must not exist or be empty)")
        ->required();
    cmd->callback([out] {
      const Rig rig = make_sample_face();
      save_rig(rig, *out);
      std::cout << "wrote " << shown_output(*out) << ": " << rig.num_vertices() << " vertices, "
                << rig.num_targets() << " targets\n";
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "info", "Describe a rig: vertices, faces, targets, constraint, landmarks");
    auto rig_args = std::make_shared<RigArgs>();
    auto feat = std::make_shared<FeatureArgs>();
    add_rig_args(*cmd, *rig_args);
    add_feature_args(*cmd, *feat);
    cmd->callback([rig_args, feat] {
      Rig rig = load_rig_args(*rig_args);
      const FeatureOptions opt = feature_options(*feat, rig);
      const auto t = unit_box_transform(rig.neutral.vertices, rig.feature_region);
      const auto landmarks = select_landmarks(rig, t, rig.feature_region, opt.landmarks);
      std::cout << "rig            " << rig.name << "\n"
                << "vertices       " << rig.num_vertices() << "\n"
                << "faces          " << rig.neutral.num_polygons() << " ("
                << rig.neutral.num_triangles() << " triangles)\n"
                << "targets        " << rig.num_targets() << "\n"
                << "constraint     " << to_string(rig.constraint) << "\n"
                << "feature region "
                << (rig.feature_region.empty() ? rig.num_vertices()
                                               : static_cast<int>(rig.feature_region.size()))
                << " vertices\n"
                << "landmarks      " << landmarks.size() << "\n"
                << "seams          " << welded_count(rig.surface_vertex) << " vertices welded\n";
      if (!rig.gltf_file.empty()) {
        std::cout << "glTF meshes   ";
        for (const auto& c : gltf_mesh_candidates(rig.gltf_file))
          std::cout << ' ' << c.name << " (" << c.targets << " targets, " << c.vertices
                    << " vertices"
                    << (c.instances > 1 ? ", " + std::to_string(c.instances) + " instances" : "")
                    << ")";
        std::cout << "\n";
      }
      std::cout << "target names  ";
      for (const auto& n : rig.target_names) std::cout << ' ' << n;
      std::cout << "\n";
      for (const auto& note : rig.notes) std::cout << "note           " << note << "\n";
      const MeshDefects defects =
          find_mesh_defects(rig.neutral.vertices, surface_triangles(rig));  // what features see
      if (defects.non_manifold_edges > 0)
        std::cout
            << "warning        " << defects.non_manifold_edges
            << " non-manifold edges (three or more triangles): curvature there is meaningless\n";
      if (defects.folded_triangles > 0)
        std::cout << "warning        " << defects.folded_triangles
                  << " folded triangles (facing a neighbour): check the export\n";
      if (defects.degenerate_triangles > 0)
        std::cout << "warning        " << defects.degenerate_triangles
                  << " triangles of zero area\n";
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "blend", "Blend the targets with given weights (Eq. 1) and write an OBJ (or a posed glTF)");
    auto rig_args = std::make_shared<RigArgs>();
    auto weights = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto gltf = std::make_shared<std::string>();
    add_rig_args(*cmd, *rig_args);
    cmd->add_option("--weights", *weights, std::string("Weights: ") + kWeightsSyntax)->required();
    cmd->add_option("-o,--output", *out, "Output OBJ");
    cmd->add_option("--write-gltf", *gltf,
                    "Write the rig posed with the weights as .glb/.gltf (a glTF rig: its own file "
                    "with those default weights, so it opens posed in Blender or three.js)");
    cmd->callback([rig_args, weights, out, gltf] {
      if (out->empty() && gltf->empty())
        throw InputError("blend: give -o FACE.obj or --write-gltf FACE.glb");
      CommandInputs in;
      add_rig_input(in, *rig_args);
      refuse_outputs_over_inputs(in, {*out, *gltf});
      const Rig rig = load_rig_args(*rig_args);
      const Eigen::VectorXd w = parse_weights(*weights, rig, "--weights");
      OutputBatch outputs;
      if (!out->empty()) write_obj(*out, rig.neutral, blend(rig, w));
      if (!gltf->empty()) write_gltf_pose(rig, w, *gltf);
      outputs.commit();
      for (const std::string* f : {out.get(), gltf.get()})
        if (!f->empty()) std::cout << "wrote " << shown_output(*f) << "\n";
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "animate",
        "Write an expression set (or a capture take) as a glTF animation, one keyframe per row");
    auto rig_args = std::make_shared<RigArgs>();
    auto expressions = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto seconds = std::make_shared<double>(1.0 / 30.0);
    add_rig_args(*cmd, *rig_args, {{expressions.get(), "EXPRESSIONS"}});
    cmd->add_option("--seconds-per-row", *seconds, "Time between keyframes (default 1/30 s)")
        ->check(positive_finite());
    cmd->add_option("-o,--output", *out, "Output .glb or .gltf")->required();
    cmd->callback([rig_args, expressions, out, seconds] {
      CommandInputs in;
      add_rig_input(in, *rig_args);
      in.files.push_back(*expressions);
      refuse_outputs_over_inputs(in, {*out});
      const Rig rig = load_rig_args(*rig_args);
      const ExpressionSet set = read_expressions(*expressions, rig);
      write_gltf_animation(rig, set, *seconds, *out);
      std::cout << "wrote " << shown_output(*out) << ": " << set.size() << " keyframes, "
                << set.size() * *seconds << " s\n";
    });
  }
}

}  // namespace blendmetric::cli
