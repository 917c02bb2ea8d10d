#include "roughlabel/io/calibration_verdict.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "roughlabel/io/files.h"

namespace roughlabel::io {

StatusOr<CalibrationVerdict> ReadCalibrationVerdict(const std::string& path) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::string text, ReadFile(path));
  CalibrationVerdict v;
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) return v;
    const YAML::Node calibration = root["calibration"];
    if (calibration && calibration.IsMap() && calibration["verdict"] &&
        calibration["verdict"].IsScalar()) {
      v.verdict = calibration["verdict"].as<std::string>();
    }
    const YAML::Node std_devs = root["std_devs"];
    if (std_devs && std_devs.IsMap()) {
      for (const auto& kv : std_devs) {
        double sigma = std::nan("");
        try {
          sigma = kv.second.as<double>();
        } catch (const YAML::Exception&) {
        }
        if (!std::isfinite(sigma)) v.non_finite_std_devs.push_back(kv.first.as<std::string>());
      }
    }
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ": not valid YAML: " + e.what());
  }
  return v;
}

}  // namespace roughlabel::io
