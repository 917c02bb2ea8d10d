// The files of `roughlabel ablate`: results.csv, results.md and the plots. Internal.
#pragma once

#include "roughlabel/core/status.h"
#include "roughlabel/pipeline/ablate.h"

namespace roughlabel::pipeline {

// Writes DIR/results.csv, DIR/results.md, DIR/plots/*.png from summary->values and ->table
// (atomically each) and fills in the paths. No wall time goes into them: the same sessions and
// variants give the same bytes.
Status WriteAblationResults(const AblateOptions& options, AblationSummary* summary);

}  // namespace roughlabel::pipeline
