// study create / study export / study import, serve, simulate-study: collecting real judgments
// (a study folder, the self-hosted experiment server, the export into responses.csv)
// and the simulation that measures adaptive vote allocation.
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "blendmetric/evaluation/metric_evaluation.h"
#include "blendmetric/experiment/expression_grid.h"
#include "blendmetric/experiment/simulated_observers.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"
#include "blendmetric/judgments/labels.h"
#include "blendmetric/render/face_renderer.h"
#include "blendmetric/report/svg_charts.h"
#include "blendmetric/server/study_export.h"
#include "blendmetric/server/study_server.h"
#include "blendmetric/server/study_store.h"
#include "blendmetric/study/response_import.h"
#include "blendmetric/study/study_folder.h"
#include "blendmetric/study/study_simulation.h"
#include "cli_common.h"
#include "progress.h"

namespace blendmetric::cli {
namespace fs = std::filesystem;
namespace {

// The built web page: --web-dir, $BLENDMETRIC_WEB_DIR, the build tree, or the install.
fs::path find_web_dir(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("BLENDMETRIC_WEB_DIR")) return env;
  std::error_code ec;
#ifdef BLENDMETRIC_WEB_BUILD_DIR
  if (fs::is_regular_file(fs::path(BLENDMETRIC_WEB_BUILD_DIR) / "index.html", ec))
    return BLENDMETRIC_WEB_BUILD_DIR;
#endif
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) return exe.parent_path().parent_path() / "share" / "blendmetric" / "web";
  return {};
}

// Stimuli from images the researcher made elsewhere: DIR/<expression id>.png.
StimulusRenderer copy_images_from(const fs::path& dir) {
  return [dir](const Rig&, const ExpressionSet& e, const std::vector<std::string>& names,
               const fs::path& out) {
    for (int i = 0; i < e.size(); ++i) {
      const fs::path src = dir / (e.ids[static_cast<size_t>(i)] + ".png");
      std::error_code ec;
      if (!fs::is_regular_file(src, ec))
        throw InputError(src.string() + ": missing stimulus image");
      fs::copy_file(src, out / names[static_cast<size_t>(i)]);
    }
  };
}

// The one OpenGL renderer (app/render, headless OSMesa): every face by the same
// front-view camera, so images differ only by expression.
StimulusRenderer built_in_renderer(int size, Progress& bar) {
  return [size, &bar](const Rig& rig, const ExpressionSet& e, const std::vector<std::string>& names,
                      const fs::path& out) {
    render::FaceRenderOptions o;
    o.width = o.height = size;
    render::FaceRenderer renderer(rig, o);
    for (int i = 0; i < e.size(); ++i) {
      render::write_png((out / names[static_cast<size_t>(i)]).string(),
                        renderer.render(e.weights.row(i).transpose()));
      bar.step(500 + 500L * (i + 1) / e.size());
    }
  };
}

void register_study_create(CLI::App& study) {
  auto* cmd = study.add_subcommand(
      "create",
      "Make a study folder: stimuli, HIT plan, qualification items, study.json, web page");
  auto rig_args = std::make_shared<RigArgs>();
  auto expressions = std::make_shared<std::string>();
  auto triplets = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto type = std::make_shared<std::string>("triplet");
  auto opt = std::make_shared<StudyCreateOptions>();
  auto web = std::make_shared<std::string>();
  auto stimuli = std::make_shared<std::string>();
  auto seeds = std::make_shared<std::string>("happy,angry,surprised,sad");
  auto feat = std::make_shared<FeatureArgs>();
  auto size = std::make_shared<int>(512);
  add_rig_args(*cmd, *rig_args,
               {{expressions.get(), "expressions.csv"}, {triplets.get(), "triplets.csv"}});
  add_feature_args(*cmd, *feat);
  cmd->add_option("--type", *type,
                  "triplet (default) or categorisation (triplets.csv is then not read; pass '-')");
  cmd->add_option("--votes", opt->design.votes_per_triplet,
                  "Workers per HIT = votes per triplet, K (default 20)");
  cmd->add_option("--questions", opt->design.questions_per_hit,
                  "Questions per HIT, controls included (default 12)");
  cmd->add_option("--controls", opt->design.controls_per_hit,
                  "Reversed control questions per HIT (default 2)");
  cmd->add_option("--qualification-items", opt->qualification.items,
                  "Qualification items with known answers (default 5)");
  cmd->add_option(
      "--seeds", *seeds,
      "Categorisation: the rig targets shown as seed faces (default happy,angry,surprised,sad)");
  cmd->add_option("--faces-per-hit", opt->faces_per_hit,
                  "Categorisation: faces per HIT (default 14)");
  cmd->add_option("--seed", opt->design.seed, "Seed of the plan (default 1)");
  cmd->add_option("--web-dir", *web,
                  "The built web page (default: the one built with this program)");
  cmd->add_option("--stimuli", *stimuli,
                  "Use DIR/<expression id>.png as stimuli instead of rendering them");
  cmd->add_option("--image-size", *size,
                  "Rendered stimuli: width and height in pixels (default 512)");
  cmd->add_option("-o,--output", *out, "The study folder to create (must not exist or be empty)")
      ->required();
  cmd->callback([=] {
    Rig rig = load_rig_args(*rig_args);
    StudyCreateOptions o = *opt;
    o.features = feature_options(*feat, rig);
    o.web_dir = find_web_dir(*web);
    if (*type == "categorisation") {
      o.type = StudyType::kCategorisation;
    } else if (*type != "triplet") {
      throw InputError("--type: must be 'triplet' or 'categorisation'");
    }
    o.seeds.clear();
    std::stringstream ss(*seeds);
    for (std::string s; std::getline(ss, s, ',');) o.seeds.push_back(s);
    const ExpressionSet e = read_expressions(*expressions, rig);
    std::vector<Triplet> t;
    std::vector<std::string> ids;
    if (o.type == StudyType::kTriplet) t = read_triplets(*triplets, e, &ids);
    if (*size < 64 || *size > 4096) throw InputError("--image-size: must be between 64 and 4096");
    Progress bar("study create", 1000);
    const StimulusRenderer render =
        stimuli->empty() ? built_in_renderer(*size, bar) : copy_images_from(*stimuli);
    const StudyCreateSummary s = create_study(
        rig, e, t, ids, o, render, *out, RunControl{[&](const std::string& stage, double f) {
          bar.step(static_cast<long>((stage == "features" ? 0.5 * f : 0.5 + 0.5 * f) * 1000));
        }});
    std::printf(
        "study folder %s: %d expressions with stimuli, %d %s in %d HITs, %d workers per HIT (%ld "
        "answers to "
        "collect), %d qualification items\nedit %s/study.json (consent, instructions, completion "
        "code), then: "
        "blendmetric serve %s\n",
        out->c_str(), s.stimuli, s.items, o.type == StudyType::kTriplet ? "triplets" : "faces",
        s.hits, s.workers_per_hit, s.questions_to_answer, s.qualification_items, out->c_str(),
        out->c_str());
  });
}

void register_study_export(CLI::App& study) {
  auto* cmd = study.add_subcommand(
      "export", "Export the collected answers as responses.csv (offline; the server may run)");
  auto dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("study", *dir, "The study folder")->required();
  cmd->add_option(
         "-o,--output", *out,
         "responses.csv (triplet studies; the qualification key goes beside it as "
         "<name>.qualification.csv) "
         "or categorisation.csv (with <name>.clusters.csv: id,cluster for `experiment --clusters`)")
      ->required();
  cmd->callback([=] {
    const fs::path d = *dir;
    refuse_outputs_over_inputs(
        {{}, {d}}, {*out, beside(*out, ".qualification.csv"), beside(*out, ".clusters.csv")});
    if (!fs::is_regular_file(d / "responses.sqlite")) {
      throw InputError((d / "responses.sqlite").string() +
                       ": no answers yet (has `blendmetric serve` run?)");
    }
    const StudyPlan plan = read_study_plan(d / "plan.json");
    const server::StudyStore store((d / "responses.sqlite").string());
    OutputBatch outputs;  // the responses and their qualification key together or not at all
    if (plan.type == StudyType::kTriplet) {
      const auto rows = server::export_responses(plan, store);
      write_responses(*out, rows);
      std::optional<fs::path> key;
      if (fs::is_regular_file(d / "qualification.csv")) {
        key = side_output(*out, beside(*out, ".qualification.csv"), "the qualification key");
        if (key) {
          const std::string text = read_file(d / "qualification.csv");
          write_file_atomically(*key, [&](std::ostream& o) { o << text; });
        }
      }
      outputs.commit();
      std::printf("%zu responses written to %s (%s%s; triplets: %s)\n", rows.size(),
                  shown_output(*out).c_str(), key ? "qualification key " : "no qualification key",
                  key ? key->c_str() : "", (d / "triplets.csv").c_str());
    } else {
      const auto rows = server::export_categorisation(plan, store);
      write_file_atomically(*out, [&](std::ostream& o) { o << server::categorisation_csv(rows); });
      const auto clusters =
          side_output(*out, beside(*out, ".clusters.csv"), "the majority clusters");
      if (clusters) {
        write_file_atomically(*clusters,
                              [&](std::ostream& o) { o << server::clusters_csv(plan, rows); });
      }
      outputs.commit();
      std::printf("%zu categorisation answers written to %s%s%s\n", rows.size(),
                  shown_output(*out).c_str(), clusters ? ", majority clusters to " : "",
                  clusters ? clusters->c_str() : "");
    }
  });
}

void register_study_import(CLI::App& study) {
  auto* cmd = study.add_subcommand(
      "import",
      "Import judgments collected elsewhere (Mechanical Turk batch results, jsPsych data)");
  auto mturk = std::make_shared<std::string>();
  auto jspsych = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto* m = cmd->add_option("--mturk", *mturk,
                            "Mechanical Turk batch results CSV (WorkerId, AssignmentId, "
                            "Input.triplet_k, Input.ref_k, Input.a_k, Input.c_k, Answer.choice_k)");
  auto* j = cmd->add_option("--jspsych", *jspsych,
                            "jsPsych data CSV (jsPsych.data.get().csv()) of the blendmetric page");
  m->excludes(j);
  cmd->add_option("-o,--output", *out, "responses.csv")->required();
  cmd->callback([=] {
    if (mturk->empty() == jspsych->empty())
      throw InputError("study import: give --mturk FILE or --jspsych FILE");
    const bool from_mturk = !mturk->empty();
    const auto rows = from_mturk ? import_mturk_results(*mturk) : import_jspsych_data(*jspsych);
    write_responses(*out, rows);
    std::printf("%zu responses from %s written to %s\n", rows.size(),
                (from_mturk ? *mturk : *jspsych).c_str(), out->c_str());
  });
}

void register_serve(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "serve",
      "Serve a study folder: the web experiment, its answers (SQLite) and a researcher view");
  auto dir = std::make_shared<std::string>();
  auto opt = std::make_shared<server::ServerOptions>();
  cmd->add_option("study", *dir, "The study folder (from `study create`)")->required();
  cmd->add_option("--host", opt->host,
                  "Address to listen on (default 127.0.0.1; 0.0.0.0 exposes it)");
  cmd->add_option("--port", opt->port, "Port (default 8080; 0 picks a free one)")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--token", opt->researcher_token,
                  "Researcher token (default: a random one, printed)");
  cmd->add_option("--threads", opt->threads, "Connections served at once (default 32, at most 256)")
      ->check(CLI::Range(1, 256));
  cmd->add_option(
         "--rate-limit", opt->rate_limit_per_second,
         "Requests per second per address and per worker, burst 5x (default: study.json's)")
      ->check(positive_finite());
  cmd->add_option("--request-timeout", opt->request_seconds,
                  "Seconds a request may take to arrive whole; slower connections are cut "
                  "(default 10)")
      ->check(positive_finite());
  cmd->add_option("--connections-per-address", opt->connections_per_address,
                  "Open connections one address may hold (default 8; 0: no limit)")
      ->check(CLI::Range(0, 100000));
  cmd->add_flag("--trust-proxy", opt->trust_proxy,
                "Behind a reverse proxy: take the client's address from X-Forwarded-For "
                "(its last entry) and leave connection limits to the proxy");
  cmd->callback([=] {
    // SIGINT / SIGTERM end the server cleanly; a waiting thread receives them.
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    server::StudyServer srv(*dir, *opt);
    const int port = srv.bind();
    std::thread waiter([&] {
      int sig = 0;
      sigwait(&set, &sig);
      srv.stop();
    });
    std::printf(
        "serving %s on http://%s:%d/\nparticipants: "
        "http://%s:%d/"
        "?PROLIFIC_PID={{%%PROLIFIC_PID%%}}&STUDY_ID={{%%STUDY_ID%%}}&SESSION_ID={{%%SESSION_ID%%}}"
        "\n"
        "researcher view: http://%s:%d/researcher#token=%s\nresearcher token: %s\n",
        dir->c_str(), opt->host.c_str(), port, opt->host.c_str(), port, opt->host.c_str(), port,
        srv.researcher_token().c_str(), srv.researcher_token().c_str());
    std::fflush(stdout);
    srv.run();
    pthread_kill(waiter.native_handle(), SIGTERM);
    waiter.join();
  });
}

void register_simulate_study(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate-study",
                                 "Adaptive vs random vote allocation with SIMULATED observers: "
                                 "test accuracy against judgments");
  auto rig_args = std::make_shared<RigArgs>();
  auto feat = std::make_shared<FeatureArgs>();
  auto adaptive = std::make_shared<bool>(false), random = std::make_shared<bool>(false);
  auto expressions = std::make_shared<std::string>();
  auto triplets = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto opt = std::make_shared<StudySimulationOptions>();
  add_rig_args(*cmd, *rig_args);
  add_feature_args(*cmd, *feat);
  cmd->add_flag("--adaptive", *adaptive,
                "Run the adaptive allocation (votes where the current metric is least sure)");
  cmd->add_flag("--random", *random, "Run the random, balanced allocation");
  cmd->add_option("--expressions", *expressions,
                  "Expressions CSV (default: 28 selected from the 0.1 grid)");
  cmd->add_option("--triplets", *triplets,
                  "Triplets CSV (default: all triplets of the expressions)");
  cmd->add_option("--budget", opt->budget, "Judgments per run (default 5 per pool triplet)")
      ->check(CLI::Range(1L, 1000000000L));
  cmd->add_option("--checkpoint", opt->checkpoint_every,
                  "Judgments between re-fits and measurements (default budget/20)");
  cmd->add_option("--repeats", opt->repeats, "Runs averaged (default 5)");
  cmd->add_option("--initial-votes", opt->initial_votes,
                  "Adaptive: balanced votes per triplet first (default 1)");
  cmd->add_option("--max-votes", opt->max_votes, "Votes per triplet at most (default 20)");
  cmd->add_option("--seed", opt->seed, "Seed (default 1)");
  cmd->add_option("-o,--output", *out, "Folder for accuracy.csv and accuracy.svg")->required();
  cmd->callback([=] {
    if (!*adaptive && !*random)
      throw InputError("simulate-study: give --adaptive, --random or both");
    Rig rig = load_rig_args(*rig_args);
    const FeatureOptions fo = feature_options(*feat, rig);
    const ExpressionSet e = expressions->empty()
                                ? select_uniform_by_distance(rig, expression_grid(rig, 0.1), 28)
                                : read_expressions(*expressions, rig);
    const std::vector<Triplet> t =
        triplets->empty() ? all_triplets(rig, e, 0.001) : read_triplets(*triplets, e);
    FeatureExtractor fx(rig, fo);
    Eigen::MatrixXd raw(e.size(), kNumFeatures);
    for (int i = 0; i < e.size(); ++i)
      raw.row(i) = fx.compute(e.weights.row(i).transpose()).transpose();
    const Eigen::MatrixXd f = normalized_features(raw);
    const PerceptionModel model = make_perception_model(rig.target_names);
    std::vector<AllocationStrategy> strategies;
    if (*random) strategies.push_back(AllocationStrategy::kRandom);
    if (*adaptive) strategies.push_back(AllocationStrategy::kAdaptive);
    Progress bar("simulate-study", 1000);
    const StudySimulationResult r = simulate_study(
        e.weights, f, model, t, strategies, *opt,
        RunControl{[&](const std::string&, double x) { bar.step(static_cast<long>(x * 1000)); }});
    fs::create_directories(*out);
    std::vector<LineSeries> series;
    write_file_atomically(fs::path(*out) / "accuracy.csv", [&](std::ostream& o) {
      o << "strategy,judgments,test_accuracy_mean,ci95_half_width,repeats\n";
      for (const auto& c : r.curves) {
        LineSeries l;
        l.name = std::string(to_string(c.strategy)) + " (simulated observers)";
        for (size_t k = 0; k < c.judgments.size(); ++k) {
          o << to_string(c.strategy) << ',' << c.judgments[k] << ',' << c.accuracy[k].mean << ','
            << c.accuracy[k].half_width << ',' << c.accuracy[k].n << '\n';
          l.x.push_back(static_cast<double>(c.judgments[k]));
          l.y.push_back(100 * c.accuracy[k].mean);
          l.band.push_back(100 * c.accuracy[k].half_width);
        }
        series.push_back(std::move(l));
      }
    });
    write_file_atomically(fs::path(*out) / "accuracy.svg", [&](std::ostream& o) {
      o << svg_line_chart("Test accuracy vs judgments (SIMULATED observers)", "judgments (votes)",
                          "test accuracy (%)", series);
    });
    std::printf(
        "SIMULATED observers: %d expressions, %d pool + %d test triplets, %ld judgments per run, "
        "%d runs\n",
        e.size(), r.pool_triplets, r.test_triplets, r.budget, opt->repeats);
    std::printf("%-10s", "judgments");
    for (const auto& c : r.curves) std::printf(" %20s", to_string(c.strategy));
    std::printf("\n");
    for (size_t k = 0; k < r.curves[0].judgments.size(); ++k) {
      std::printf("%-10ld", r.curves[0].judgments[k]);
      for (const auto& c : r.curves) {
        if (k < c.accuracy.size())
          std::printf("       %6.2f%% +/- %4.2f", 100 * c.accuracy[k].mean,
                      100 * c.accuracy[k].half_width);
      }
      std::printf("\n");
    }
    std::printf("written: %s/accuracy.csv, %s/accuracy.svg\n", out->c_str(), out->c_str());
  });
}

void register_cblearn_export(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "cblearn-triplets", "Export labels as cblearn-style triplets (anchor,near,far) for Python");
  auto labels = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("labels", *labels, "labels.csv (from aggregate)")->required();
  cmd->add_option("-o,--output", *out,
                  "triplets CSV: anchor,near,far as 0-based indices; the ids go beside it as "
                  "<name>.ids.csv (index,id)")
      ->required();
  cmd->callback([=] {
    const ExpressionSet e = label_expressions(*labels);
    const auto l = read_labels(*labels, e);
    const auto ids = side_output(*out, beside(*out, ".ids.csv"), "the ids (.ids.csv)");
    OutputBatch outputs;  // the triplets and their ids together or not at all
    write_cblearn_triplets(*out, l);
    if (ids) {
      write_file_atomically(*ids, [&](std::ostream& o) {
        o << "index,id\n";
        for (int i = 0; i < e.size(); ++i)
          o << i << ',' << csv_escape(e.ids[static_cast<size_t>(i)]) << '\n';
      });
    }
    outputs.commit();
    std::printf("%zu triplets over %d expressions written to %s%s%s%s\n", l.size(), e.size(),
                shown_output(*out).c_str(), ids ? " (ids in " : "", ids ? ids->c_str() : "",
                ids ? ")" : "");
  });
}

}  // namespace

void register_collection_commands(CLI::App& app) {
  auto* study = app.add_subcommand(
      "study",
      "Crowd studies: create a study folder, export its answers, import answers from elsewhere");
  study->require_subcommand(1);
  register_study_create(*study);
  register_study_export(*study);
  register_study_import(*study);
  register_serve(app);
  register_simulate_study(app);
  register_cblearn_export(app);
}

}  // namespace blendmetric::cli
