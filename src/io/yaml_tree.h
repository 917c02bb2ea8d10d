// Internal to io: structural checks of a parsed YAML document that yaml-cpp does not make.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "roughlabel/core/status.h"

namespace roughlabel::io::internal {

// The most nodes CheckYamlTree visits (aliases are followed, so a "billion laughs" document
// of a few hundred bytes is refused instead of walked for hours). A rig file has ~100.
inline constexpr int kMaxYamlNodes = 100000;

// An error naming `source` and the key path (e.g. `camera.fx`) when a mapping repeats a key
// (yaml-cpp keeps both and finds only the first, so a repeated key would be silently
// ignored), a mapping key is not a scalar, or the document has more than kMaxYamlNodes nodes.
Status CheckYamlTree(const YAML::Node& root, const std::string& source);

}  // namespace roughlabel::io::internal
