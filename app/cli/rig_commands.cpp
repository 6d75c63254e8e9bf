// sample-face, info, blend.
#include <iostream>
#include <memory>

#include "blendmetric/features/landmarks.h"
#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "cli_common.h"

namespace blendmetric::cli {

void register_rig_commands(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand("sample-face", "Write the built-in procedural sample face as a rig folder");
    auto out = std::make_shared<std::string>();
    cmd->add_option("-o,--output", *out, "Output rig folder (must not exist or be empty)")->required();
    cmd->callback([out] {
      const Rig rig = make_sample_face();
      save_rig(rig, *out);
      std::cout << "wrote " << *out << ": " << rig.num_vertices() << " vertices, "
                << rig.num_targets() << " targets\n";
    });
  }
  {
    auto* cmd = app.add_subcommand("info", "Describe a rig: vertices, faces, targets, constraint, landmarks");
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
                << "faces          " << rig.neutral.num_polygons() << " (" << rig.neutral.num_triangles()
                << " triangles)\n"
                << "targets        " << rig.num_targets() << "\n"
                << "constraint     " << to_string(rig.constraint) << "\n"
                << "feature region "
                << (rig.feature_region.empty() ? rig.num_vertices() : static_cast<int>(rig.feature_region.size()))
                << " vertices\n"
                << "landmarks      " << landmarks.size() << "\n"
                << "target names  ";
      for (const auto& n : rig.target_names) std::cout << ' ' << n;
      std::cout << "\n";
    });
  }
  {
    auto* cmd = app.add_subcommand("blend", "Blend the targets with given weights (Eq. 1) and write an OBJ");
    auto rig_args = std::make_shared<RigArgs>();
    auto weights = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    add_rig_args(*cmd, *rig_args);
    cmd->add_option("--weights", *weights, "Comma-separated weights, one per target")->required();
    cmd->add_option("-o,--output", *out, "Output OBJ")->required();
    cmd->callback([rig_args, weights, out] {
      CommandInputs in;
      add_rig_input(in, *rig_args);
      refuse_outputs_over_inputs(in, {*out});
      const Rig rig = load_rig_args(*rig_args);
      const Eigen::VectorXd w = parse_weights(*weights, rig, "--weights");
      write_obj(*out, rig.neutral, blend(rig, w));
      std::cout << "wrote " << *out << "\n";
    });
  }
}

}  // namespace blendmetric::cli
