// The depth-sensitive flood fill the paper uses twice: to grow the forest's hand blob back into the
// borders its threshold cut (clean_hand_mask.h), and to fix the misalignment of colour labels, whose
// hand colour lands beside the hand seen in depth (label_hand_from_color.h). Breadth first from the
// seed pixels, a pixel joins when it is a 4-neighbour of a joined pixel, has a reading, lies within
// `allowed`, and its depth differs from that neighbour's by less than the step: the fill follows
// continuous surfaces and stops at depth edges, however the seeds' colour or probability was wrong.
#pragma once

#include <opencv2/core/mat.hpp>

namespace handpose {

// seeds, allowed: CV_8UC1 of the depth's size, non-zero = set (an empty `allowed` admits every
// pixel); depth: CV_16UC1. max_steps >= 0 bounds how many 4-neighbour steps a pixel may lie from the
// nearest seed along the fill (a geodesic radius over the surface; -1 = unbounded). Returns CV_8UC1,
// 255 = the seeds and every pixel the fill reached.
cv::Mat FloodFillDepth(const cv::Mat& seeds, const cv::Mat& depth, const cv::Mat& allowed, float depth_step_mm,
                       int max_steps = -1);

}  // namespace handpose
