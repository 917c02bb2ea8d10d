#include "roughlabel/core/options_check.h"

#include <algorithm>
#include <thread>

namespace roughlabel {

Status InField(const std::string& prefix, const Status& inner) {
  if (inner.ok()) return inner;
  const std::string& m = inner.message();
  if (m.find('`') == std::string::npos) return inner.WithContext(prefix);
  std::string out;
  bool open = false;
  for (char c : m) {
    out += c;
    if (c == '`') {
      open = !open;
      if (open) out += prefix + ".";
    }
  }
  return Status::Error(out);
}

Status AllPositive(std::initializer_list<std::pair<const char*, double>> fields) {
  for (const auto& [name, value] : fields) {
    ROUGHLABEL_CHECK_FIELD(Positive(value), name, "> 0", value);
  }
  return Status::Ok();
}

Status AllNonNegative(std::initializer_list<std::pair<const char*, double>> fields) {
  for (const auto& [name, value] : fields) {
    ROUGHLABEL_CHECK_FIELD(NonNegative(value), name, ">= 0", value);
  }
  return Status::Ok();
}

Status AllInRange(std::initializer_list<BoundedField> fields) {
  for (const BoundedField& f : fields) {
    const bool above_lo = f.lo_open ? f.value > f.lo : f.value >= f.lo;
    if (above_lo && f.value <= f.hi) continue;  // false for NaN
    std::ostringstream range;
    range << (f.lo_open ? "(" : "[") << f.lo << ", " << f.hi << "]";
    if (f.unit[0] != '\0') range << ' ' << f.unit;
    return FieldError(f.name, "in " + range.str(), f.value);
  }
  return Status::Ok();
}

int ResolveThreads(int requested) {
  if (requested > 0) return std::min(requested, kMaxThreads);
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(cores, 1, kMaxThreads);
}

}  // namespace roughlabel
