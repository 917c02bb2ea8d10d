// `roughlabel inspect`: what is in a bag, and what is wrong with its stamps (SPEC §9).
#pragma once

#include <string>

#include "roughlabel/core/status.h"
#include "roughlabel/io/bag_reader.h"

namespace roughlabel::pipeline {

StatusOr<io::BagSummary> InspectBag(const std::string& bag_path);

// A table for people: one row per topic, then the stamp problems.
std::string FormatBagSummary(const io::BagSummary& summary);
// JSON with the keys of SPEC §9 ("duration_s", "start_s", "end_s", "topics": [{"name",
// "type", "count", "rate_hz"}]) plus the other figures of the table.
std::string BagSummaryToJson(const io::BagSummary& summary);

}  // namespace roughlabel::pipeline
