#pragma once

namespace roughlabel {
inline constexpr const char* kVersion = "0.1.0";
}  // namespace roughlabel
