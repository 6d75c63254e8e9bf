#include "blendmetric/study/study_config.h"

#include <nlohmann/json.hpp>
#include <random>

#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"
#include "parse_json.h"

namespace blendmetric {
namespace {

using nlohmann::json;

const char* const kFormat = "blendmetric-study-config";

// Reads typed fields of one JSON object and rejects keys nobody read.
class Fields {
 public:
  Fields(const json& j, std::string where, std::string source)
      : j_(j), where_(std::move(where)), source_(std::move(source)) {
    if (!j_.is_object()) fail(where_.empty() ? "the top level" : where_, "must be an object");
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(source_ + ": '" + key + "': " + what);
  }
  std::string path(const std::string& key) const {
    return where_.empty() ? key : where_ + "." + key;
  }
  const json* get(const std::string& key) {
    read_.push_back(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  void text(const std::string& key, std::string& out) {
    if (const json* v = get(key)) {
      if (!v->is_string()) fail(path(key), "must be a string");
      out = v->get<std::string>();
    }
  }
  void number(const std::string& key, double& out, double lo, double hi) {
    if (const json* v = get(key)) {
      if (!v->is_number()) fail(path(key), "must be a number");
      const double x = v->get<double>();
      if (!(x >= lo && x <= hi)) {
        fail(path(key), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      }
      out = x;
    }
  }
  void integer(const std::string& key, int& out, int lo, int hi) {
    if (const json* v = get(key)) {
      if (!v->is_number_integer()) fail(path(key), "must be an integer");
      const long long x = v->get<long long>();
      if (x < lo || x > hi) {
        fail(path(key), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      }
      out = static_cast<int>(x);
    }
  }
  void flag(const std::string& key, bool& out) {
    if (const json* v = get(key)) {
      if (!v->is_boolean()) fail(path(key), "must be true or false");
      out = v->get<bool>();
    }
  }
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (std::find(read_.begin(), read_.end(), it.key()) == read_.end()) {
        fail(path(it.key()), "unknown key");
      }
    }
  }

 private:
  const json& j_;
  std::string where_, source_;
  std::vector<std::string> read_;
};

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
  Fields top(j, "", source);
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
  if (const json* v = top.get("instructions")) {
    if (!v->is_array()) top.fail("instructions", "must be an array of strings");
    c.instructions.clear();
    for (const json& page : *v) {
      if (!page.is_string()) top.fail("instructions", "must be an array of strings");
      c.instructions.push_back(page.get<std::string>());
    }
  }
  top.text("payment_note", c.payment_note);
  top.flag("qualification_gate", c.qualification_gate);
  top.number("hit_timeout_minutes", c.hit_timeout_minutes, 0.1, 24 * 60);
  top.number("claim_timeout_minutes", c.claim_timeout_minutes, 0.1, 24 * 60);
  top.integer("max_unanswered_per_address", c.max_unanswered_per_address, 0, 1000000);
  top.integer("hits_per_participant", c.hits_per_participant, 0, 1000000);
  top.number("rate_limit_per_second", c.rate_limit_per_second, 0.1, 1e6);
  if (const json* v = top.get("completion")) {
    Fields f(*v, "completion", source);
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
  if (const json* v = top.get("adaptive")) {
    Fields f(*v, "adaptive", source);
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
