// The methods of eval/methods/, one factory each; registry.cc lists them in
// the order of the paper's tables.
#pragma once

#include <memory>

#include "eval/method.h"

namespace futureloc::eval {

class DepthRetrieval;

// (1) A trajectory along the gaze at the median moving speed of the training
// walks of the test frame's environment.
std::unique_ptr<Method> MakeGoingStraight();
// (2) k nearest training frames by subsampled depth; their futures in their
// own camera's coordinates, placed at the test camera.
std::unique_ptr<Method> MakePure2d(std::shared_ptr<DepthRetrieval> retrieval);
// (3) The same neighbours; their futures in their own ego frame, placed in
// the test image's ego frame (its ground plane and gaze).
std::unique_ptr<Method> MakeGroundPlane2d(std::shared_ptr<DepthRetrieval> retrieval);
// (4) and (5) k nearest EgoSpace maps in the test image's pitch bin, without
// and with the paper's trajectory optimisation (its Eq. "min"); `mixed`: the
// ablation row with one model for both environments.
std::unique_ptr<Method> MakeEgoSpace(bool optimize, bool mixed = false);
// EgoSpace w/ opt. with a proximity term that keeps the retrieved timing
// (EvalContext::proximity_weight).
std::unique_ptr<Method> MakeEgoSpaceProximity();
// EgoSpace w/ opt.'s ranking reordered by non-maximum suppression of radius
// EvalContext::nms_radius_m (egospace_nms.cc): the diversity conjecture.
std::unique_ptr<Method> MakeEgoSpaceNms();
// Reorders a method's trajectories (and their optimisation changes) by
// NonMaximumSuppressionOrder.
void ReorderByNonMaximumSuppression(MethodOutput& output, double radius_m);

// A method read from its predictions (external.cc): `spec` is NAME=FILE or
// FILE; `points` the trajectories' length. Throws InputError naming the file
// and line for a bad file, UsageError for a bad or taken name.
std::unique_ptr<Method> ReadExternalMethod(const std::string& spec, int points);

}  // namespace futureloc::eval
