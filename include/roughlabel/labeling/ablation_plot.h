// The pictures of `roughlabel ablate`: a bar chart per metric and a line plot per sweep, as RGB
// CV_8UC3 images. Pure: pipeline/ablate writes them.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "roughlabel/evaluation/ablation_table.h"

namespace roughlabel::labeling {

// One horizontal bar per variant of `table` with a value of `metric` (in table order, names on
// the left): the mean over sessions, a +-1 sd error bar, the number; the best variant's bar in
// orange. `title` on top. An image saying "no values" when no variant has one.
cv::Mat RenderAblationBars(const evaluation::AblationTable& table, const std::string& metric,
                           const std::string& title, int width_px = 900);

// `y_metric` against `x_metric` (both means over sessions, y with a +-1 sd bar): the variants
// in `line_variants` joined in x order (the sweep), every other variant with both values as a
// red diamond with its name (e.g. the calibrated result on a sweep of injected errors).
cv::Mat RenderAblationSweep(const evaluation::AblationTable& table, const std::string& x_metric,
                            const std::string& y_metric,
                            const std::vector<std::string>& line_variants, const std::string& title,
                            int width_px = 760, int height_px = 480);

}  // namespace roughlabel::labeling
