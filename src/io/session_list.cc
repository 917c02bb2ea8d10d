#include "roughlabel/io/session_list.h"

#include <glob.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>

#include "roughlabel/io/files.h"
#include "yaml_tree.h"

namespace roughlabel::io {
namespace {

namespace fs = std::filesystem;

const std::set<std::string> kTopKeys = {"rig", "sessions"};
const std::set<std::string> kSessionKeys = {"name", "bag", "rig", "trajectory", "calibrate", "skip"};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string List(const std::set<std::string>& keys) {
  std::string list;
  for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
  return list;
}

// "sessions.yaml: line 4: " (the line of `node`, when yaml-cpp knows it).
std::string At(const std::string& source, const YAML::Node& node) {
  const int line = node.Mark().line;
  return source + ": " + (line >= 0 ? "line " + std::to_string(line + 1) + ": " : "");
}

std::string Kind(const YAML::Node& node) {
  return node.IsMap()        ? "a mapping"
         : node.IsSequence() ? "a list"
         : node.IsNull()     ? "an empty value"
                             : "a value";
}

// A non-empty path from `node` (a scalar), or an error "<where>`key` ...".
StatusOr<std::string> GetPath(const YAML::Node& node, const std::string& where,
                              const std::string& key) {
  if (!node.IsScalar() || node.Scalar().empty()) {
    return Status::Error(where + "`" + key + "` must be a file path, not " +
                         (node.IsScalar() ? "an empty string" : Kind(node)));
  }
  const std::string& path = node.Scalar();
  if (path.find('\0') != std::string::npos) {
    return Status::Error(where + "`" + key + "` contains a NUL character; write a plain path");
  }
  return path;
}

std::string Resolve(const std::string& base_dir, const std::string& path) {
  if (base_dir.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(base_dir) / path).lexically_normal().string();
}

// One entry of `sessions:`; `number` counts from 1.
StatusOr<SessionEntry> ParseSession(const YAML::Node& node, size_t number,
                                    const std::string& default_rig, const std::string& source,
                                    const std::string& base_dir) {
  std::string where = At(source, node) + "session " + std::to_string(number);
  if (!node.IsMap()) {
    return Status::Error(where + " must be a mapping like {name: run_001, bag: run_001.bag}, " +
                         "not " + Kind(node));
  }
  SessionEntry s;
  const YAML::Node name = node["name"];
  if (!name) return Status::Error(where + ": missing key `name` (the session's folder name)");
  if (!name.IsScalar() || name.Scalar().empty()) {
    return Status::Error(where + ": `name` must be a folder name like run_001, not " +
                         (name.IsScalar() ? "an empty string" : Kind(name)));
  }
  s.name = name.Scalar();
  if (const Status ok = CheckSessionName(s.name); !ok.ok()) {
    return Status::Error(where + ": `name` " + ok.message());
  }
  where += " (`" + s.name + "`): ";
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();  // CheckYamlTree: every key is a scalar
    if (kSessionKeys.count(key) == 0) {
      return Status::Error(where + "unknown key `" + key + "` (allowed: " + List(kSessionKeys) +
                           ")");
    }
  }
  if (!node["bag"]) return Status::Error(where + "missing key `bag` (the session's .bag file)");
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::string bag, GetPath(node["bag"], where, "bag"));
  s.bag_path = Resolve(base_dir, bag);
  if (node["rig"]) {
    ROUGHLABEL_ASSIGN_OR_RETURN(const std::string rig, GetPath(node["rig"], where, "rig"));
    s.rig_path = Resolve(base_dir, rig);
  } else if (!default_rig.empty()) {
    s.rig_path = default_rig;
  } else {
    return Status::Error(where + "no `rig`: give the session a `rig:` or the file a top-level " +
                         "`rig:` for every session");
  }
  if (node["trajectory"]) {
    ROUGHLABEL_ASSIGN_OR_RETURN(const std::string trajectory,
                                GetPath(node["trajectory"], where, "trajectory"));
    s.trajectory_path = Resolve(base_dir, trajectory);
  }
  if (const YAML::Node calibrate = node["calibrate"]) {
    bool value = true;
    if (!calibrate.IsScalar() || !YAML::convert<bool>::decode(calibrate, value)) {
      return Status::Error(
          where + "`calibrate` must be true or false, not " +
          (calibrate.IsScalar() ? "'" + calibrate.Scalar() + "'" : Kind(calibrate)));
    }
    s.calibrate = value;
  }
  if (const YAML::Node skip = node["skip"]) {
    if (!skip.IsScalar() || skip.Scalar().empty() || skip.Scalar().find('\n') != std::string::npos) {
      return Status::Error(where + "`skip` must be a one-line reason (e.g. skip: \"IMU cable "
                                   "loose\"), not " +
                           (skip.IsScalar() ? "an empty or multi-line string" : Kind(skip)));
    }
    s.skip_reason = skip.Scalar();
  }
  return s;
}

StatusOr<std::vector<SessionEntry>> ParseRoot(const YAML::Node& root, const std::string& source,
                                              const std::string& base_dir) {
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (kTopKeys.count(key) == 0) {
      return Status::Error(At(source, kv.first) + "unknown top-level key `" + key +
                           "` (allowed: " + List(kTopKeys) + ")");
    }
  }
  std::string default_rig;
  if (const YAML::Node rig = root["rig"]) {
    ROUGHLABEL_ASSIGN_OR_RETURN(default_rig, GetPath(rig, At(source, rig), "rig"));
    default_rig = Resolve(base_dir, default_rig);
  }
  const YAML::Node sessions = root["sessions"];
  if (!sessions || sessions.IsNull() || (sessions.IsSequence() && sessions.size() == 0)) {
    return Status::Error(source + ": no sessions; list them under `sessions:` as " +
                         "`- {name: run_001, bag: bags/run_001.bag}`");
  }
  if (!sessions.IsSequence()) {
    return Status::Error(At(source, sessions) + "`sessions` must be a list (`- {name: ..., " +
                         "bag: ...}` lines), not " + Kind(sessions));
  }
  std::vector<SessionEntry> list;
  std::map<std::string, size_t> number_of;  // lower-case name -> session number
  for (const YAML::Node& node : sessions) {
    ROUGHLABEL_ASSIGN_OR_RETURN(SessionEntry s,
                                ParseSession(node, list.size() + 1, default_rig, source, base_dir));
    const auto [it, inserted] = number_of.emplace(Lower(s.name), list.size() + 1);
    if (!inserted) {
      return Status::Error(At(source, node) + "session " + std::to_string(list.size() + 1) + " (`" +
                           s.name + "`): `name` repeats session " + std::to_string(it->second) +
                           " (`" + list[it->second - 1].name +
                           "`; names are compared ignoring case); give every session its own");
    }
    list.push_back(std::move(s));
  }
  std::sort(list.begin(), list.end(),
            [](const SessionEntry& a, const SessionEntry& b) { return a.name < b.name; });
  return list;
}

}  // namespace

Status CheckSessionName(const std::string& name) {
  if (name.empty()) return Status::Error("is empty; a session needs a folder name like run_001");
  if (static_cast<int>(name.size()) > kMaxSessionNameChars) {
    return Status::Error("'" + name.substr(0, 20) + "...' has " + std::to_string(name.size()) +
                         " characters, more than " + std::to_string(kMaxSessionNameChars) +
                         "; use a shorter name");
  }
  for (const char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-') continue;
    return Status::Error("'" + name + "' is not a safe folder name (letters, digits, . _ - only)");
  }
  if (name[0] == '.') {
    return Status::Error("'" + name + "' starts with '.' (a hidden folder, or . and ..)");
  }
  const std::string lower = Lower(name);
  if (lower == "dataset" || lower.rfind("batch_", 0) == 0) {
    return Status::Error("'" + name + "' is reserved for the batch's own output (`dataset`, " +
                         "`batch_*`); rename the session");
  }
  return Status::Ok();
}

StatusOr<std::vector<SessionEntry>> ParseSessionList(const std::string& yaml_text,
                                                     const std::string& source,
                                                     const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return Status::Error(source + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) {
    return Status::Error(source + ": a session list must be a YAML mapping with `sessions:` " +
                         "(and optionally `rig:`)");
  }
  ROUGHLABEL_RETURN_IF_ERROR(internal::CheckYamlTree(root, source));
  try {
    return ParseRoot(root, source, base_dir);
  } catch (const YAML::Exception& e) {
    // Every access above checks its node's kind; this is the net under them.
    return Status::Error(source + ": unexpected YAML structure: " + e.what());
  }
}

StatusOr<std::vector<SessionEntry>> ReadSessionList(const std::string& yaml_path) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::string text, ReadFile(yaml_path));
  return ParseSessionList(text, yaml_path, fs::path(yaml_path).parent_path().string());
}

StatusOr<std::vector<SessionEntry>> SessionsFromGlob(const std::string& pattern,
                                                     const std::string& rig_path) {
  if (pattern.empty()) return Status::Error("--bags: the pattern is empty; e.g. 'bags/*.bag'");
  if (rig_path.empty()) {
    return Status::Error("--bags '" + pattern + "': no rig; give --rig (one rig for every bag)");
  }
  glob_t g{};
  const int rc = glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<std::string> matches;
  if (rc == 0) matches.assign(g.gl_pathv, g.gl_pathv + g.gl_pathc);
  globfree(&g);
  if (rc == GLOB_NOMATCH || (rc == 0 && matches.empty())) {
    return Status::Error("--bags '" + pattern + "' matches no file; check the folder and quote " +
                         "the pattern so that the shell does not expand it");
  }
  if (rc != 0) {
    return Status::Error("--bags '" + pattern + "': glob failed (" +
                         (rc == GLOB_NOSPACE ? "out of memory" : "a folder could not be read") +
                         ")");
  }
  std::vector<SessionEntry> list;
  std::map<std::string, std::string> path_of;  // lower-case name -> bag path
  for (const std::string& m : matches) {
    std::error_code ec;
    if (fs::is_directory(m, ec)) {
      return Status::Error("--bags '" + pattern + "' matches the folder " + m +
                           "; the pattern must match bag files only (e.g. end it in *.bag)");
    }
    SessionEntry s;
    s.name = fs::path(m).stem().string();
    s.bag_path = m;
    s.rig_path = rig_path;
    if (const Status ok = CheckSessionName(s.name); !ok.ok()) {
      return Status::Error("--bags '" + pattern + "': the session name of " + m + " " +
                           ok.message() + " (or list the sessions in a sessions.yaml)");
    }
    const auto [it, inserted] = path_of.emplace(Lower(s.name), m);
    if (!inserted) {
      return Status::Error("--bags '" + pattern + "': " + it->second + " and " + m +
                           " give the same session name `" + s.name + "` (file names compared " +
                           "ignoring case); rename one or list the sessions in a sessions.yaml");
    }
    list.push_back(std::move(s));
  }
  std::sort(list.begin(), list.end(),
            [](const SessionEntry& a, const SessionEntry& b) { return a.name < b.name; });
  return list;
}

}  // namespace roughlabel::io
