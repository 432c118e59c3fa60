// Where the person changes in a sequence of keypoint targets, told by the hand's size, and each
// person's scale (NYU's test set holds two people in one label file; one scale for both leaves the
// second's fits millimetres off). Every sample_step-th frame is fitted with a free scale (all 42
// coefficients, LM, as EstimateIkScale does); the series of their log scales is split in two where
// the two sides' squared deviations from their means are least, and the split is kept when the sides'
// median scales differ by at least min_scale_change and each side holds min_person_frames; each side
// is split again the same way, up to max_people. A kept split is placed at the first frame between its
// two samples whose own free-scale fit is nearer the later person's median. Each person's scale is
// then EstimateIkScale over that person's first frames, so that a sequence of one person gets
// exactly the scale it had without this step.
#pragma once

#include <vector>

#include "handpose/ik/ik_objective.h"
#include "handpose/ik/solve_ik_sequence.h"

namespace handpose {

// frames as SolveIkSequence takes them; options' scale_fit, scale_frames, solver.parallel and people
// are used. Returns the people in frame order (at least one, the first starting at frame 0).
std::vector<PersonScale> FindPersonScales(const IkObjective& objective, const std::vector<std::vector<IkTarget>>& frames,
                                          const IkSequenceOptions& options);

}  // namespace handpose
