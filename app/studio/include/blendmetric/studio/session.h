// The Studio's session: what is open and how it is set, saved atomically as JSON on exit
// and by the autosave, restored on start, so neither a crash nor a quit loses work.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace blendmetric::studio {

// What a recent file was opened as, so File > Recent opens it the same way again (an OBJ
// may be a reference face or a rig of its own). kByPath: from a session written before
// recent files had kinds, opened by what the path is.
enum class RecentKind { kByPath, kRig, kReferenceFace, kExpressions, kMetric };

struct RecentFile {
  std::string path;
  RecentKind kind = RecentKind::kByPath;
  bool operator==(const RecentFile&) const = default;
};

// "rig", "reference face", "expressions", "metric" ("" for kByPath), as the session and
// the Recent menu write it; and back (an unknown name reads as kByPath).
const char* to_string(RecentKind kind);
RecentKind parse_recent_kind(const std::string& name);

struct Session {
  std::string rig = "sample-face";        // as load_rig takes it
  std::vector<double> identity;           // ICT-FaceKit: the person's identity coefficients, if any
  std::map<std::string, double> weights;  // slider values by target name
  std::map<std::string, double> reference_weights;  // when the reference is an expression
  std::string reference_file;                       // when the reference is a face file
  std::string expressions;                          // expression set shown in the matrix panel
  std::string metric;                               // metric.json; empty = the shipped default
  std::string overlay = "none";
  bool wireframe = false, landmarks = false, side_by_side = true;
  int isolines = 0;
  bool mirror = false;              // Mirror L/R in the morph panel
  std::vector<std::string> locked;  // targets the fit keeps at their value
  std::map<std::string, std::vector<double>>
      ranges;                      // fit range [min, max] by target, when narrower than [0, 1]
  std::vector<RecentFile> recent;  // most recent first, at most 10
};

// Where the session lives by default: $BLENDMETRIC_STUDIO_SESSION, else
// $XDG_CONFIG_HOME/blendmetric/studio-session.json, else ~/.config/blendmetric/...
std::filesystem::path default_session_path();

// Reads a session; a missing file gives the defaults. Throws InputError naming the file
// and field for a malformed one.
Session load_session(const std::filesystem::path& path);
// Writes atomically (temporary file, then rename), creating the folder.
void save_session(const std::filesystem::path& path, const Session& session);
// Renames a session file that could not be read to "<path>.unreadable-<k>" (the first
// free k), so saving the new session loses nothing; returns the new name, or empty when
// there was no file or it could not be renamed.
std::filesystem::path keep_unreadable_session(const std::filesystem::path& path);
std::string session_json(const Session& session);

// A path as the session stores it: absolute and resolved (resolved_path), so that it
// opens again from any working directory and one file has one spelling; "" and
// "sample-face" (names, not paths) as they are.
std::string session_path_of(const std::string& path);

// Puts `path` (session_path_of it), opened as `kind`, first in the recent list (one entry
// per file, at most 10).
void add_recent(Session& session, const std::string& path, RecentKind kind);

}  // namespace blendmetric::studio
