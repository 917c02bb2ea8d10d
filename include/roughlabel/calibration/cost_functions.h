// Ceres cost functions of the calibration factor graph (SPEC §8), by kind: the parameter
// blocks they share (parameter_blocks.h), the within-interval motion model (motion_model.h),
// the visual factors (visual_cost.h), the motion factors between keyframes (motion_cost.h,
// and the accelerometer's in inertial_cost.h) and the priors (prior_cost.h).
#pragma once

#include "roughlabel/calibration/motion_cost.h"
#include "roughlabel/calibration/motion_model.h"
#include "roughlabel/calibration/parameter_blocks.h"
#include "roughlabel/calibration/prior_cost.h"
#include "roughlabel/calibration/visual_cost.h"
