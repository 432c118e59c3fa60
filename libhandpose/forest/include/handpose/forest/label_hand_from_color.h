// Ground-truth hand masks from RGB-D captures of hands painted red, the way the paper labelled its
// forest's training set (Tompson et al. 2014, section 3): an HSV distance to the paint's colour, a
// median filter, a graph cut on colour and depth, and a depth-sensitive flood fill that fixes the
// misalignment between the colour and the depth images.
//
// The colour image is registered to the depth image only approximately (one homography, or none),
// so the paint lands a few pixels beside the hand seen in depth, by an amount that depends on depth
// (parallax between the two cameras). The steps:
//  1. colour: HandColorDistance (hand_color_distance.h) <= 1, then a median filter;
//  2. hand depth: the median depth of the strongly red pixels of the nearest red blob of at least
//     min_blob_pixels (the hands are the nearest red thing of a capture); pixels without depth or farther than
//     depth_band_mm from it are definite background from here on (a red-ish object elsewhere in the
//     room, and paint spilled onto the background by the misalignment, are cut);
//  3. graph cut (cv::grabCut) over the colour mask's neighbourhood, seeded from the colour result:
//     strongly red (distance <= definite_distance) = definite foreground, the rest of the colour mask
//     probable foreground, a band of grabcut_margin_px around it probable background, everything else
//     definite background. The cut sees colour and depth: its image is R, G and, in place of B (of
//     little use against red paint), the depth relative to the hand's, 128 +- 127 over depth_band_mm;
//  4. depth-sensitive flood fill (flood_fill_depth.h): the cut's pixels are split at depth edges, the
//     largest pieces (keep_largest_blobs.h) seed a fill over continuous depth, at most
//     flood_radius_px steps over the surface, within the depth band. Hand pixels whose paint the
//     misalignment moved off them are reached (they are on the hand's surface, near it); pixels at
//     another depth, and paint spilled on the arm behind the hand, are not, and drop out.
// Pixel sizes are for the image given (the defaults suit 640x480).
#pragma once

#include <opencv2/core/mat.hpp>

#include "handpose/forest/hand_color_distance.h"

namespace handpose {

struct HandLabelOptions {
  // The paint and the colour distance (reference colour, hue and saturation tolerances, minimum value).
  HandColorOptions color;
  // Median filter aperture on the thresholded colour mask (odd; 1 = none).
  int median_size = 5;
  // Colour distance under which a pixel is definitely hand for the graph cut (0 < it <= 1).
  float definite_distance = 0.5f;
  // Pixels whose depth differs from the hand's median depth by more than this (mm) are background.
  float depth_band_mm = 150;
  // Graph cut: iterations of cv::grabCut (0 = skip the cut, keep the median-filtered colour mask),
  // the width (pixels) of the probable-background band around the colour mask, and whether depth
  // replaces the blue channel of the cut's image (otherwise the cut sees R, G, B).
  int grabcut_iterations = 3;
  int grabcut_margin_px = 12;
  bool grabcut_depth_channel = true;
  // Depth-sensitive flood fill: neighbours join when their depths differ by less than this (mm), at
  // most flood_radius_px steps from the seeds (about the misalignment expected; every step past it
  // also grows the label into the arm at the wrist, where colour is the only cue).
  float flood_depth_step_mm = 15;
  int flood_radius_px = 4;
  // Pieces of the cut (split at depth edges) kept as the flood fill's seeds: the largest max_blobs of
  // at least min_blob_pixels each (fingers curled in front of the palm are pieces of their own).
  int max_blobs = 3;
  int min_blob_pixels = 50;

  void Check() const;
};

// rgb: CV_8UC3, R, G, B order, registered approximately to depth; depth: CV_16UC1 millimetres (0 = no
// reading) of the same size. Returns CV_8UC1, 255 = hand (only pixels with depth), all 0 when no
// pixel has the paint's colour. Throws Error on empty images, wrong types or sizes, bad options.
cv::Mat LabelHandFromColor(const cv::Mat& rgb, const cv::Mat& depth, const HandLabelOptions& options = {});

}  // namespace handpose
