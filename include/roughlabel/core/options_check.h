// Validation of Options structs: every `XOptions` has `Status Check() const` whose message
// names the offending field in backquotes (`radius_m must be > 0`, with the value); a struct
// that holds another prefixes the inner field's path (`solver.pixel_sigma_px`). Apps
// translate field paths into their flag names (apps/flags.h), so the library never knows a
// flag and the user still reads the flag to fix.
#pragma once

#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>

#include "roughlabel/core/status.h"

namespace roughlabel {

// "`field` must be <requirement> (got <value>)".
template <typename T>
Status FieldError(const std::string& field, const std::string& requirement, const T& value) {
  std::ostringstream s;
  s << '`' << field << "` must be " << requirement << " (got " << value << ")";
  return Status::Error(s.str());
}

// Field-path prefix for a nested struct's Check(): every backquoted field becomes
// `prefix.field` ("`x` needs `y`" -> "`p.x` needs `p.y`"); a message that names no field gets
// "prefix: " in front.
Status InField(const std::string& prefix, const Status& inner);

// Range checks that also refuse NaN (every comparison with NaN is false).
inline bool Positive(double x) { return x > 0.0 && std::isfinite(x); }
inline bool NonNegative(double x) { return x >= 0.0 && std::isfinite(x); }
inline bool InRange(double x, double lo, double hi) { return x >= lo && x <= hi; }

// The first of `fields` (name, value) that is not > 0 (>= 0), as a FieldError.
Status AllPositive(std::initializer_list<std::pair<const char*, double>> fields);
Status AllNonNegative(std::initializer_list<std::pair<const char*, double>> fields);

// A field with the closed range where its value still makes sense; `lo_open` makes the lower
// end open ("(0, 20] m/s^2"). Upper bounds keep a huge value (1e300) from reaching sizes,
// loops and allocations.
struct BoundedField {
  const char* name;
  double value;
  double lo, hi;
  const char* unit;  // "m", "s", "" ...
  bool lo_open = false;
};
// The first of `fields` outside its range, as "`name` must be in [lo, hi] unit (got v)".
Status AllInRange(std::initializer_list<BoundedField> fields);

// Returns the first error of a chain: ROUGHLABEL_CHECK_FIELD(Positive(radius_m), "radius_m",
// "> 0", radius_m).
#define ROUGHLABEL_CHECK_FIELD(condition, field, requirement, value)              \
  do {                                                                            \
    if (!(condition)) return ::roughlabel::FieldError(field, requirement, value); \
  } while (0)

// The largest image side (px) any Options accepts: camera images, resized images, crops.
constexpr int kMaxImageSidePx = 8192;

// Worker threads: `requested` > 0 as given (capped at kMaxThreads), 0 = every core the
// machine reports (at least 1). The one meaning of --threads for every command.
constexpr int kMaxThreads = 256;
int ResolveThreads(int requested);

}  // namespace roughlabel
