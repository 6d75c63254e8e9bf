#include "blendmetric/study/study_config.h"

#include <nlohmann/json.hpp>
#include <random>

#include "../io/json_fields.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"

namespace blendmetric {
namespace {

using nlohmann::json;

const char* const kFormat = "blendmetric-study-config";

}  // namespace

const char* to_string(StudyType type) {
  return type == StudyType::kTriplet ? "triplet" : "categorisation";
}

StudyConfig default_study_config(StudyType type, unsigned long seed) {
  StudyConfig c;
  c.type = type;
  std::mt19937_64 rng(seed ^ 0x5bd1e995u);
  const char* alphabet = "ABCDEFGHJKLMNPQRSTUVWXYZ23456789";
  for (int i = 0; i < 8; ++i) c.completion.code += alphabet[rng() % 32];
  for (int i = 0; i < 8; ++i) c.completion.screened_out_code += alphabet[rng() % 32];
  c.completion.redirect_url = "https://app.prolific.com/submissions/complete?cc={code}";
  // A complete text a participant can read as it is; a researcher adds the names, the
  // institution and the ethics approval their board asks for (README, "Running a crowd
  // study").
  c.consent =
      "<p>You are invited to take part in a study on how people perceive facial expressions. "
      "You will see rendered faces and choose which of two faces is more similar to a third. "
      "It takes about 5 minutes.</p>"
      "<p>Taking part is voluntary. You may stop at any time by closing this page (on "
      "Prolific: return the study). Your answers are stored with your Prolific ID only, "
      "which is used to pay you and is not published; no other personal data are collected. "
      "For questions, write to the researcher through Prolific's messages.</p>";
  if (type == StudyType::kTriplet) {
    c.title = "Which face is more similar?";
    // .bm-keys is shown only on a device with a keyboard and a mouse (style.css).
    c.instructions = {
        "<p>Each screen shows three faces in a row. The face in the <b>middle</b> is the "
        "reference.</p>"
        "<p>Tap or click the face on the left (<b>A</b>) or on the right (<b>C</b>) that looks "
        "<b>more similar</b> to the reference<span class=\"bm-keys\">, or press the key "
        "<b>A</b> or <b>C</b></span>.</p>",
        "<p>Judge the facial expression as a whole. Some questions appear twice.</p>"
        "<p><b>The practice decides:</b> a few easy questions with clear answers come first. "
        "If a practice answer differs from the expected one, the study ends after the "
        "practice (you get a code for Prolific), so take them carefully.</p>"};
  } else {
    c.title = "Which expression is this?";
    c.instructions = {
        "<p>Each screen shows one face at the top and a few example expressions below it.</p>"
        "<p>Tap or click the example that the face is <b>most similar</b> to<span "
        "class=\"bm-keys\">, or press its number key</span>.</p>"};
  }
  c.payment_note = "Payment is made through Prolific after the study is completed.";
  return c;
}

StudyConfig parse_study_config(const std::string& text, const std::string& source) {
  const json j = detail::parse_json(text, source);
  StudyConfig c;
  detail::JsonFields top(j, source);
  std::string format, type = "triplet";
  top.text("format", format);
  if (format != kFormat) top.fail("format", std::string("must be \"") + kFormat + "\"");
  int version = 0;
  top.integer("version", version, 1, 1);
  top.text("type", type);
  if (type == "triplet") {
    c.type = StudyType::kTriplet;
  } else if (type == "categorisation") {
    c.type = StudyType::kCategorisation;
  } else {
    top.fail("type", "must be \"triplet\" or \"categorisation\"");
  }
  top.text("title", c.title);
  top.text("consent", c.consent);
  if (const json* v = top.find("instructions")) {
    c.instructions = top.texts(*v, "instructions");
  }
  top.text("payment_note", c.payment_note);
  top.flag("qualification_gate", c.qualification_gate);
  top.number("hit_timeout_minutes", c.hit_timeout_minutes, 0.1, 24 * 60);
  top.number("claim_timeout_minutes", c.claim_timeout_minutes, 0.1, 24 * 60);
  top.integer("max_unanswered_per_address", c.max_unanswered_per_address, 0, 1000000);
  top.integer("hits_per_participant", c.hits_per_participant, 0, 1000000);
  top.number("rate_limit_per_second", c.rate_limit_per_second, 0.1, 1e6);
  if (top.find("completion") != nullptr) {
    detail::JsonFields f = top.object("completion");
    f.text("code", c.completion.code);
    f.text("redirect_url", c.completion.redirect_url);
    f.text("screened_out_code", c.completion.screened_out_code);
    f.text("message", c.completion.message);
    f.finish();
    const std::string& url = c.completion.redirect_url;
    if (!url.empty() && url.rfind("https://", 0) != 0 && url.rfind("http://", 0) != 0) {
      f.fail("completion.redirect_url", "must start with https:// or http://");
    }
  }
  if (top.find("adaptive") != nullptr) {
    detail::JsonFields f = top.object("adaptive");
    f.flag("enabled", c.adaptive.enabled);
    f.integer("initial_votes", c.adaptive.initial_votes, 1, 100000);
    f.integer("max_votes", c.adaptive.max_votes, 1, 100000);
    f.integer("refit_every", c.adaptive.refit_every, 1, 100000000);
    f.finish();
    if (c.adaptive.max_votes < c.adaptive.initial_votes) {
      f.fail("adaptive.max_votes", "must be at least initial_votes");
    }
  }
  top.finish();
  return c;
}

StudyConfig read_study_config(const std::filesystem::path& path) {
  return parse_study_config(read_file(path), path.string());
}

std::string study_config_json(const StudyConfig& c) {
  json j;
  j["format"] = kFormat;
  j["version"] = 1;
  j["type"] = to_string(c.type);
  j["title"] = c.title;
  j["consent"] = c.consent;
  j["instructions"] = c.instructions;
  j["payment_note"] = c.payment_note;
  j["qualification_gate"] = c.qualification_gate;
  j["hit_timeout_minutes"] = c.hit_timeout_minutes;
  j["claim_timeout_minutes"] = c.claim_timeout_minutes;
  j["max_unanswered_per_address"] = c.max_unanswered_per_address;
  j["hits_per_participant"] = c.hits_per_participant;
  j["rate_limit_per_second"] = c.rate_limit_per_second;
  j["completion"] = {{"code", c.completion.code},
                     {"redirect_url", c.completion.redirect_url},
                     {"screened_out_code", c.completion.screened_out_code},
                     {"message", c.completion.message}};
  j["adaptive"] = {{"enabled", c.adaptive.enabled},
                   {"initial_votes", c.adaptive.initial_votes},
                   {"max_votes", c.adaptive.max_votes},
                   {"refit_every", c.adaptive.refit_every}};
  return j.dump(2) + "\n";
}

void write_study_config(const std::filesystem::path& path, const StudyConfig& c) {
  write_file_atomically(path, [&](std::ostream& o) { o << study_config_json(c); });
}

}  // namespace blendmetric
