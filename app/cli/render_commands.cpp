// render, stimuli: pictures of faces from the one OpenGL renderer (headless, OSMesa).
#include <cstdio>
#include <iostream>
#include <memory>

#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/io/atomic_folder.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/render/image_size.h"
#include "blendmetric/render/stimuli.h"
#include "blendmetric/rig/expression_set.h"
#include "cli_common.h"
#include "progress.h"

namespace blendmetric::cli {
namespace {

struct ImageArgs {
  std::string size = "512x512";
  std::string background = "white";
};

void add_image_args(CLI::App& cmd, ImageArgs& args) {
  cmd.add_option("--size", args.size, "Image size WxH in pixels (default 512x512)");
  cmd.add_option("--background", args.background, "white (default), grey, dark or transparent");
}

render::FaceRenderOptions image_options(const ImageArgs& args) {
  render::FaceRenderOptions o;
  const render::ImageSize s = render::parse_image_size(args.size, 1, 8192, "--size");
  o.width = s.width;
  o.height = s.height;
  o.background = render::parse_background(args.background, "--background");
  return o;
}

}  // namespace

void register_render_commands(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand("render", "Render one expression of a rig to a PNG (headless)");
    auto rig_args = std::make_shared<RigArgs>();
    auto img = std::make_shared<ImageArgs>();
    auto weights = std::make_shared<std::string>();
    auto expressions = std::make_shared<std::string>();
    auto id = std::make_shared<std::string>();
    auto overlay = std::make_shared<std::string>("none");
    auto range = std::make_shared<std::string>();
    auto isolines = std::make_shared<int>(0);
    auto wireframe = std::make_shared<bool>(false);
    auto landmarks = std::make_shared<bool>(false);
    auto no_bar = std::make_shared<bool>(false);
    auto reference = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    add_rig_args(*cmd, *rig_args);
    add_image_args(*cmd, *img);
    auto* w = cmd->add_option("--weights", *weights,
                              std::string("Weights: ") + kWeightsSyntax + " (default: neutral)");
    auto* e =
        cmd->add_option("--expressions", *expressions, "Expression set CSV to take --id from");
    w->excludes(e);
    cmd->add_option("--id", *id, "Expression id in --expressions");
    cmd->add_option("--overlay", *overlay,
                    "Per-vertex overlay: none, saliency, k_mean, k_gauss, k_min, k_max, "
                    "displacement, distance");
    cmd->add_option("--range", *range, "Overlay range MIN,MAX (default: 2nd-98th percentile)");
    cmd->add_option("--isolines", *isolines,
                    "Isoline intervals across the overlay range (default 0: none)");
    cmd->add_flag("--wireframe", *wireframe, "Draw the mesh's polygon edges");
    cmd->add_flag("--landmarks", *landmarks, "Draw the feature landmarks as points");
    cmd->add_flag("--no-color-bar", *no_bar, "Leave out the overlay's colour bar");
    cmd->add_option("--reference", *reference,
                    "Reference face OBJ (same topology) for --overlay distance");
    cmd->add_option("-o,--output", *out, "Output PNG")->required();
    cmd->callback([=] {
      const Rig rig = load_rig_args(*rig_args);
      Eigen::VectorXd wv = Eigen::VectorXd::Zero(rig.num_targets());
      if (!expressions->empty()) {
        if (id->empty()) throw InputError("--expressions: give the expression's --id");
        const ExpressionSet set = read_expressions(*expressions, rig);
        const int row = set.index_of(*id);
        if (row < 0) throw InputError(*expressions, 0, "no expression with id '" + *id + "'");
        wv = set.weights.row(row).transpose();
      } else if (!id->empty()) {
        throw InputError("--id: give the --expressions file it refers to");
      } else if (!weights->empty()) {
        wv = parse_weights(*weights, rig, "--weights");
      }
      render::FaceRenderOptions o = image_options(*img);
      o.overlay = parse_overlay(*overlay, "--overlay");
      o.isolines = *isolines;
      if (o.isolines < 0 || o.isolines > 100) throw InputError("--isolines: give 0 to 100");
      o.wireframe = *wireframe;
      o.landmarks = *landmarks;
      o.color_bar = !*no_bar;
      if (!range->empty()) {
        double lo = 0, hi = 0;
        char tail = 0;
        if (std::sscanf(range->c_str(), "%lf,%lf%c", &lo, &hi, &tail) != 2 || !(hi > lo)) {
          throw InputError("--range: '" + *range + "' is not MIN,MAX with MIN < MAX");
        }
        o.range = render::ScalarRange{lo, hi};
      }
      Mesh ref;
      const Positions* ref_positions = nullptr;
      if (!reference->empty()) {
        ref = read_mesh(*reference);
        if (ref.num_vertices() != rig.num_vertices()) {
          throw InputError(*reference, 0,
                           "has " + std::to_string(ref.num_vertices()) + " vertices, the rig " +
                               std::to_string(rig.num_vertices()));
        }
        ref_positions = &ref.vertices;
      } else if (o.overlay == OverlayField::kDistance) {
        throw InputError("--overlay distance: give the --reference face");
      }
      render::FaceRenderer renderer(rig, o);
      render::write_png(*out, renderer.render(wv, ref_positions));
      std::cout << "wrote " << shown_output(*out) << " (" << o.width << "x" << o.height;
      if (o.overlay != OverlayField::kNone) {
        std::cout << ", " << to_string(o.overlay) << " " << renderer.last_range().min << " to "
                  << renderer.last_range().max;
      }
      std::cout << ")\n";
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "stimuli", "Render one PNG per expression, framed identically, as a study shows them");
    auto rig_args = std::make_shared<RigArgs>();
    auto img = std::make_shared<ImageArgs>();
    auto expressions = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    add_rig_args(*cmd, *rig_args, {{expressions.get(), "EXPRESSIONS.csv"}});
    add_image_args(*cmd, *img);
    cmd->add_option("-o,--output", *out, "Output folder (must not exist or be empty)")->required();
    cmd->callback([=] {
      const Rig rig = load_rig_args(*rig_args);
      const ExpressionSet set = read_expressions(*expressions, rig);
      const render::FaceRenderOptions o = image_options(*img);
      Progress bar("stimuli", set.size());
      write_folder_atomically(*out, [&](const std::filesystem::path& dir) {
        render::write_stimuli(rig, set, o, dir, [&](int done, int) { bar.step(done); });
      });
      std::cout << "wrote " << set.size() << " images to " << *out << "\n";
    });
  }
}

// Thumbnails for the experiment report: face_0000.png... (ids need not be file names).
std::vector<std::string> report_thumbnails(const Rig& rig, const ExpressionSet& set,
                                           const std::filesystem::path& dir) {
  render::FaceRenderOptions o;
  o.width = o.height = 192;
  render::FaceRenderer renderer(rig, o);
  std::vector<std::string> names;
  for (int i = 0; i < set.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "face_%04d.png", i);
    render::write_png(dir / name, renderer.render(set.weights.row(i).transpose()));
    names.push_back(name);
  }
  return names;
}

}  // namespace blendmetric::cli
