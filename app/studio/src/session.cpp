#include "blendmetric/studio/session.h"

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"
#include "blendmetric/io/resolved_path.h"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace blendmetric::studio {

fs::path default_session_path() {
  if (const char* p = std::getenv("BLENDMETRIC_STUDIO_SESSION"); p && *p) return p;
  fs::path base;
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) {
    base = x;
  } else if (const char* h = std::getenv("HOME"); h && *h) {
    base = fs::path(h) / ".config";
  } else {
    base = ".";
  }
  return base / "blendmetric" / "studio-session.json";
}

const char* to_string(RecentKind kind) {
  switch (kind) {
    case RecentKind::kByPath:
      return "";
    case RecentKind::kRig:
      return "rig";
    case RecentKind::kReferenceFace:
      return "reference face";
    case RecentKind::kExpressions:
      return "expressions";
    case RecentKind::kMetric:
      return "metric";
  }
  return "";
}

RecentKind parse_recent_kind(const std::string& name) {
  for (RecentKind k : {RecentKind::kRig, RecentKind::kReferenceFace, RecentKind::kExpressions,
                       RecentKind::kMetric}) {
    if (name == to_string(k)) return k;
  }
  return RecentKind::kByPath;
}

std::string session_json(const Session& s) {
  json j;
  j["format"] = "blendmetric-studio-session";
  j["version"] = 1;
  j["rig"] = s.rig;
  if (!s.identity.empty()) j["identity"] = s.identity;
  j["weights"] = s.weights;
  j["reference_weights"] = s.reference_weights;
  j["reference_file"] = s.reference_file;
  j["expressions"] = s.expressions;
  j["metric"] = s.metric;
  j["overlay"] = s.overlay;
  j["wireframe"] = s.wireframe;
  j["landmarks"] = s.landmarks;
  j["side_by_side"] = s.side_by_side;
  j["isolines"] = s.isolines;
  j["mirror"] = s.mirror;
  j["locked"] = s.locked;
  j["ranges"] = s.ranges;
  json recent = json::array();
  for (const RecentFile& r : s.recent)
    recent.push_back(json{{"path", r.path}, {"kind", to_string(r.kind)}});
  j["recent"] = recent;
  return j.dump(2) + "\n";
}

Session load_session(const fs::path& path) {
  Session s;
  if (!fs::exists(path)) return s;
  json j;
  try {
    j = json::parse(read_file(path));
  } catch (const json::exception&) {
    throw InputError(path.string(), 0, "invalid JSON: not a session file");
  }
  // Messages as core's JSON files give them: "<file>: field '<path>': <what>".
  auto bad = [&](const std::string& field, const std::string& what) {
    throw InputError(path.string() + ": field '" + field + "': " + what);
  };
  auto field = [&](const char* name, auto& out) {
    if (!j.contains(name)) return;
    try {
      j.at(name).get_to(out);
    } catch (const json::exception&) {
      bad(name, "has the wrong type");
    }
  };
  if (j.value("format", "") != "blendmetric-studio-session") {
    bad("format", "must be \"blendmetric-studio-session\"");
  }
  field("rig", s.rig);
  field("identity", s.identity);
  field("weights", s.weights);
  field("reference_weights", s.reference_weights);
  field("reference_file", s.reference_file);
  field("expressions", s.expressions);
  field("metric", s.metric);
  field("overlay", s.overlay);
  field("wireframe", s.wireframe);
  field("landmarks", s.landmarks);
  field("side_by_side", s.side_by_side);
  field("isolines", s.isolines);
  field("mirror", s.mirror);
  field("locked", s.locked);
  field("ranges", s.ranges);
  for (const auto& [name, range] : s.ranges) {
    if (range.size() != 2) bad("ranges." + name, "must be [min, max]");
  }
  // Each entry {"path", "kind"}; a bare path (sessions before kinds) is opened by path.
  if (j.contains("recent")) {
    const json& recent = j.at("recent");
    if (!recent.is_array()) bad("recent", "has the wrong type");
    for (const json& r : recent) {
      if (r.is_string()) {
        s.recent.push_back({r.get<std::string>(), RecentKind::kByPath});
      } else if (r.is_object() && r.contains("path") && r.at("path").is_string()) {
        s.recent.push_back({r.at("path").get<std::string>(),
                            parse_recent_kind(r.contains("kind") && r.at("kind").is_string()
                                                  ? r.at("kind").get<std::string>()
                                                  : "")});
      } else {
        bad("recent", "has an entry that is neither a path nor {path, kind}");
      }
    }
  }
  return s;
}

fs::path keep_unreadable_session(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return {};
  for (int k = 1; k < 1000; ++k) {
    const fs::path kept = path.string() + ".unreadable-" + std::to_string(k);
    if (fs::exists(kept, ec)) continue;
    fs::rename(path, kept, ec);
    return ec ? fs::path() : kept;
  }
  return {};
}

void save_session(const fs::path& path, const Session& session) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  const std::string text = session_json(session);
  write_file_atomically(path, [&](std::ostream& o) { o << text; });
}

std::string session_path_of(const std::string& path) {
  if (path.empty() || path == "sample-face") return path;
  return resolved_path(path).string();
}

void add_recent(Session& s, const std::string& path, RecentKind kind) {
  const std::string stored = session_path_of(path);
  std::erase_if(s.recent, [&](const RecentFile& r) { return session_path_of(r.path) == stored; });
  s.recent.insert(s.recent.begin(), RecentFile{stored, kind});
  if (s.recent.size() > 10) s.recent.resize(10);
}

}  // namespace blendmetric::studio
