// study.json: what a researcher edits about a crowd study after `study create` — the
// texts the participant reads (consent, instructions, payment note), the completion
// settings (Prolific completion code and redirect) and the server's timing rules. The
// design itself (HITs, votes, qualification items) is fixed at creation in plan.json.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace blendmetric {

enum class StudyType { kTriplet, kCategorisation };
const char* to_string(StudyType type);

struct CompletionSettings {
  std::string code;               // Prolific completion code shown and sent on finishing
  std::string redirect_url;       // "{code}" is replaced by the code; empty: no redirect
  std::string screened_out_code;  // for participants who fail the qualification test
  std::string message = "Thank you! Your answers have been saved.";
};

struct AdaptiveSettings {
  bool enabled = false;
  int initial_votes = 5;  // every triplet gets this many votes from the plan first
  int max_votes = 20;     // then votes go where the metric is least sure, up to this many
  int refit_every = 200;  // answers between re-fits of the metric
};

struct StudyConfig {
  StudyType type = StudyType::kTriplet;
  std::string title = "Which face is more similar?";
  std::string consent;                    // HTML written by the researcher
  std::vector<std::string> instructions;  // HTML pages
  std::string payment_note;
  CompletionSettings completion;
  bool qualification_gate = true;   // end the session of a participant who fails it
  double hit_timeout_minutes = 30;  // an unfinished HIT is given to someone else after this
  // A HIT claimed but not answered at all is withdrawn after this (and leaves no trace),
  // so sessions that never answer cannot hold the study's slots for hit_timeout_minutes.
  double claim_timeout_minutes = 5;
  // HITs one client address may hold unanswered at once (0: no limit). Participants behind
  // one network (a lab) start a few at a time; a script claiming every HIT is stopped.
  int max_unanswered_per_address = 8;
  // HITs one participant (worker id) may complete (0: no limit). On Prolific a participant
  // is paid for one submission, so a participant who reopens the link after finishing is
  // shown the completion page and code again instead of being given a new, unpaid HIT.
  int hits_per_participant = 1;
  double rate_limit_per_second = 20;  // requests per address (and per worker), burst 5x
  AdaptiveSettings adaptive;
};

// The defaults for a new study of `type`, with a random completion code from `seed`.
StudyConfig default_study_config(StudyType type, unsigned long seed);

// Reads study.json. Unknown keys are an error (a misspelt key would silently keep a
// default); every field is type-checked. Errors name the file and the key.
StudyConfig read_study_config(const std::filesystem::path& path);
StudyConfig parse_study_config(const std::string& json_text, const std::string& source);
// Writes study.json atomically, every field spelt out so a researcher sees what to edit.
void write_study_config(const std::filesystem::path& path, const StudyConfig& config);
std::string study_config_json(const StudyConfig& config);

}  // namespace blendmetric
