// Flags bound to Options fields, so that the Options structs hold the only defaults.
//
// Each command lists its flags once, in an X-macro table of (gflags type, flag, field path,
// help), e.g.
//   #define LABEL_FLAGS(X) X(double, min_speed_mps, min_speed_mps, "Mean speed below ...")
// and expands it three times:
//   LABEL_FLAGS(ROUGHLABEL_DEFINE_FLAG)            // at namespace scope, after
//                                                  // `const Options kDefaults;`: the flag's
//                                                  // default is the field's default
//   LABEL_FLAGS(ROUGHLABEL_SET_FIELD)              // in Run: options.field = FLAGS_flag
//   LABEL_FLAGS(ROUGHLABEL_FIELD_FLAG)             // in a FieldFlags list: field -> --flag
// A flag whose value is converted (km/h to m/s, a name to an enum) is written out by hand and
// takes its default from the struct the same way.
#pragma once

#include <gflags/gflags.h>

#include <string>
#include <utility>
#include <vector>

#include "roughlabel/core/status.h"

namespace roughlabel::apps {

// gflags wants a const char* default for strings.
inline const char* FlagDefault(const std::string& value) { return value.c_str(); }
template <typename T>
T FlagDefault(const T& value) {
  return value;
}

// Field path ("solver.pixel_sigma_px") -> flag name ("calib_pixel_sigma_px").
using FieldFlags = std::vector<std::pair<std::string, std::string>>;

// The message of an Options Check() error with every backquoted field path that `fields`
// knows replaced by its flag: "`solver.pixel_sigma_px` must be > 0" becomes
// "--calib_pixel_sigma_px must be > 0".
std::string WithFlagNames(const std::string& message, const FieldFlags& fields);

// Whether the user set the flag (command line or flagfile), even to its default value.
bool FlagGiven(const char* name);

}  // namespace roughlabel::apps

#define ROUGHLABEL_DEFINE_FLAG(type, flag, field, help) \
  DEFINE_##type(flag, ::roughlabel::apps::FlagDefault(kDefaults.field), help);
#define ROUGHLABEL_SET_FIELD(type, flag, field, help) options.field = FLAGS_##flag;
#define ROUGHLABEL_FIELD_FLAG(type, flag, field, help) {#field, #flag},
