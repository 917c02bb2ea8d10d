#include "yaml_tree.h"

#include <set>

namespace roughlabel::io::internal {
namespace {

Status Walk(const YAML::Node& node, const std::string& path, const std::string& source,
            int* visited) {
  if (++*visited > kMaxYamlNodes) {
    return Status::Error(source + ": more than " + std::to_string(kMaxYamlNodes) +
                         " YAML nodes (counting aliases); a rig file has about a hundred");
  }
  if (node.IsSequence()) {
    size_t i = 0;
    for (const YAML::Node& child : node) {
      ROUGHLABEL_RETURN_IF_ERROR(
          Walk(child, path + "[" + std::to_string(i++) + "]", source, visited));
    }
  } else if (node.IsMap()) {
    std::set<std::string> keys;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        return Status::Error(source + ": a key under `" + (path.empty() ? "(top level)" : path) +
                             "` is not a plain name (a list or mapping used as a key)");
      }
      const std::string key = kv.first.Scalar();
      const std::string full = path.empty() ? key : path + "." + key;
      if (!keys.insert(key).second) {
        return Status::Error(source + ": key `" + full +
                             "` appears twice; keep one (YAML would silently use the first)");
      }
      ROUGHLABEL_RETURN_IF_ERROR(Walk(kv.second, full, source, visited));
    }
  }
  return Status::Ok();
}

}  // namespace

Status CheckYamlTree(const YAML::Node& root, const std::string& source) {
  int visited = 0;
  try {
    return Walk(root, "", source, &visited);
  } catch (const YAML::Exception& e) {
    return Status::Error(source + ": malformed YAML structure: " + e.what());
  }
}

}  // namespace roughlabel::io::internal
