#!/usr/bin/env python3
"""Does the ConvNet fail on poses unlike its training poses? For each view of a synth dataset, the
distance of its articulation (pose coefficients 7-42: wrist, fingers, twists; radians) to the nearest
training pose, against the view's heat-map error from `evaluate heatmaps --report`. Prints the rank
correlation, over all views and over the views whose palm faces the camera, and the error by quartile
of that distance.

Then, digit by digit (where the report has `view_keypoint_errors_px`): does a digit's heat-map error
follow how far that digit's own angles are from the nearest training pose's ("own"), or how far the
rest of the hand is ("rest")? A network that places each digit from local evidence fails with its own
distance only; one that recognises whole-hand configurations fails with the rest's too (as it also
does where the other digits hide this one, which these figures cannot tell apart). Prints rank
correlations and partial rank correlations (each with the other distance held out) over the front
views' digits, and the median error split at the median own and rest distances.

  scripts/heatmap-error-vs-pose-distance.py TRAINING_POSES.jsonl DATASET_DIR HEATMAP_REPORT.json

TRAINING_POSES.jsonl is a poses file (fit-keypoints, track) whose poses the training frames were made
around (synth --example-poses); DATASET_DIR holds the synth output's coefficients.txt."""
import json
import math
import statistics
import sys


def ranks(values):
    order = sorted(range(len(values)), key=lambda i: values[i])
    result = [0] * len(values)
    for rank, i in enumerate(order):
        result[i] = rank
    return result


def spearman(x, y):
    rx, ry = ranks(x), ranks(y)
    mx, my = statistics.mean(rx), statistics.mean(ry)
    covariance = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    return covariance / math.sqrt(sum((a - mx) ** 2 for a in rx) * sum((b - my) ** 2 for b in ry))


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    poses_path, dataset, report_path = sys.argv[1:]
    with open(poses_path) as f:
        training = [json.loads(line)["coefficients"] for line in f if line.strip()]
    with open(f"{dataset}/coefficients.txt") as f:
        views = [[float(v) for v in line.split()] for line in f if line.strip()]
    with open(report_path) as f:
        report = json.load(f)
    errors, facing = report["view_errors_px"], report["view_palm_facing"]
    if not (len(views) == len(errors) == len(facing)):
        sys.exit(f"{dataset}: {len(views)} views of coefficients, {len(errors)} in {report_path}")

    def articulation_distance(a, b):
        return math.sqrt(sum((a[i] - b[i]) ** 2 for i in range(6, 42)))

    nearest = [min(articulation_distance(v, t) for t in training) for v in views]
    print(f"views {len(views)}: rank correlation of error and distance {spearman(nearest, errors):.3f}"
          f" (distance and palm facing {spearman(nearest, facing):.3f})")
    front = [i for i in range(len(views)) if facing[i] > 0.5]
    print(f"palm towards the camera, {len(front)} views: rank correlation "
          f"{spearman([nearest[i] for i in front], [errors[i] for i in front]):.3f}")
    pairs = sorted((nearest[i], errors[i]) for i in front)
    quarter = len(pairs) // 4
    for q in range(4):
        part = pairs[q * quarter:(q + 1) * quarter] if q < 3 else pairs[3 * quarter:]
        print(f"  quartile {q + 1}: distance {part[0][0]:.2f}-{part[-1][0]:.2f} rad, heat-map error median "
              f"{statistics.median(e for _, e in part):.3f} px, mean {statistics.mean(e for _, e in part):.3f} px")
    if "view_keypoint_errors_px" in report:
        digit_analysis(training, views, report, front)


# LibHand's articulation coefficients (0-based) of each digit, by the prefix of its NYU keypoints:
# LibHand's finger F0 (finger1) is NYU's F1, the little finger; F3 is NYU's F4, the index.
DIGIT_COEFFICIENTS = {"TH_": [8, 9, 10, 11, 12, 41], "F1_": list(range(13, 19)) + [37],
                      "F2_": list(range(19, 25)) + [38], "F3_": list(range(25, 31)) + [39],
                      "F4_": list(range(31, 37)) + [40]}


def partial(r_xy, r_xz, r_yz):
    """Correlation of x and y with z held out, from the three pairwise correlations."""
    return (r_xy - r_xz * r_yz) / math.sqrt((1 - r_xz ** 2) * (1 - r_yz ** 2))


def digit_analysis(training, views, report, front):
    names = [k["name"] for k in report["keypoints"]]
    keypoint_errors = report["view_keypoint_errors_px"]
    # Per digit: its coefficients, the rest of the articulation's, its keypoints.
    digits = [(coefficients, [c for c in range(6, 42) if c not in coefficients],
               [k for k, name in enumerate(names) if name.startswith(prefix)])
              for prefix, coefficients in DIGIT_COEFFICIENTS.items()]
    own, rest, error = [], [], []
    for i in front:
        v = views[i]
        for coefficients, others, keypoints in digits:
            own.append(math.sqrt(min(sum((v[c] - t[c]) ** 2 for c in coefficients) for t in training)))
            rest.append(math.sqrt(min(sum((v[c] - t[c]) ** 2 for c in others) for t in training)))
            error.append(statistics.mean(keypoint_errors[i][k] for k in keypoints))
    r_own, r_rest, r_between = spearman(error, own), spearman(error, rest), spearman(own, rest)
    print(f"digits of the front views, {len(error)}: rank correlation of a digit's error with its own "
          f"distance {r_own:.3f}, with the rest's {r_rest:.3f} (own and rest {r_between:.3f})")
    print(f"  partial: own with the rest held out {partial(r_own, r_rest, r_between):.3f}, "
          f"rest with own held out {partial(r_rest, r_own, r_between):.3f}")
    own_median, rest_median = statistics.median(own), statistics.median(rest)
    print(f"  median error, split at own {own_median:.2f} rad and rest {rest_median:.2f} rad:")
    for own_far in (False, True):
        cells = []
        for rest_far in (False, True):
            part = [e for e, o, r in zip(error, own, rest) if (o > own_median) == own_far and (r > rest_median) == rest_far]
            cells.append(f"rest {'far ' if rest_far else 'near'} {statistics.median(part):.3f} px ({len(part)})"
                         if part else f"rest {'far ' if rest_far else 'near'} -")
        print(f"    own {'far ' if own_far else 'near'}: " + ", ".join(cells))


if __name__ == "__main__":
    main()
