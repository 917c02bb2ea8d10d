#include "command_help.h"

#include <gflags/gflags.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace roughlabel::apps {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The shortest form of a double that reads back the same ("0.3", not gflags'
// "0.29999999999999999").
std::string ShortDouble(const std::string& text) {
  const double v = std::strtod(text.c_str(), nullptr);
  for (int precision = 6; precision <= 17; ++precision) {
    std::ostringstream s;
    s.precision(precision);
    s << v;
    if (std::strtod(s.str().c_str(), nullptr) == v) return s.str();
  }
  return text;
}

void PrintFlag(std::ostream& out, const gflags::CommandLineFlagInfo& f) {
  const std::string value = f.type == "string"   ? "\"" + f.default_value + "\""
                            : f.type == "double" ? ShortDouble(f.default_value)
                                                 : f.default_value;
  out << "  --" << f.name << " (" << f.type << ", default " << value << "): ";
  out << f.description << "\n";
}

}  // namespace

bool WantsCommandHelp(int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    for (const char* help : {"--help", "-help", "-h", "--helpshort", "-helpshort"}) {
      if (std::strcmp(argv[i], help) == 0) return true;
    }
  }
  return false;
}

void PrintCommandHelp(std::ostream& out, const std::string& command, const std::string& usage,
                      const std::vector<std::string>& shared) {
  std::vector<gflags::CommandLineFlagInfo> all;
  gflags::GetAllFlags(&all);  // sorted by name
  out << "usage: roughlabel " << usage << "\n\n" << command << " flags:\n";
  for (const auto& f : all) {
    if (EndsWith(f.filename, "apps/" + command + "_command.cc")) PrintFlag(out, f);
  }
  out << "\nshared flags:\n";
  for (const auto& f : all) {
    if (std::find(shared.begin(), shared.end(), f.name) != shared.end()) PrintFlag(out, f);
  }
  out << "\n--helpfull lists every flag, including the libraries' (glog, Ceres).\n";
}

}  // namespace roughlabel::apps
