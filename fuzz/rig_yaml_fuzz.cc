// Fuzzes the rig / Kalibr YAML reader (io/rig_io.h): any bytes give a rig or an error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "roughlabel/io/rig_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto rig = roughlabel::io::ParseRigYaml(text, "fuzz.yaml");
  if (rig.ok()) {
    // What we write must read back.
    const auto again = roughlabel::io::ParseRigYaml(roughlabel::io::RigToYaml(*rig), "again.yaml");
    if (!again.ok()) __builtin_trap();
  }
  return 0;
}
