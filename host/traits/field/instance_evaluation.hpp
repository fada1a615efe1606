// Plant instances against labelled truth, by the definitions of Liu et al. (2026): a true plant
// is a TP when the instance that holds most of it holds all of it (but a tolerance) and little
// else; FN when it is missed, split (its instance holds less than that) or taken into an instance
// that is mostly a neighbour's; FP when its instance holds all of it but also a part of a
// neighbour or of the ground. An instance that is no true plant's (a fragment, or a plant where
// there is none) is an FP too.
#pragma once
#include <cstddef>
#include <vector>

namespace phenorig::traits {

struct InstanceScores {
  size_t truth = 0, predicted = 0;
  size_t tp = 0, fp = 0, fn = 0;
  double precision = 0, recall = 0, f_score = 0;
  double iou = 0;  // mean over true plants of the point IoU with the instance that holds most of it (0 when missed)
};

// truth, predicted: an instance per point, -1 for ground and unassigned. tolerance: the fraction
// of a plant its instance may miss, and of an instance that may belong elsewhere, for a TP.
InstanceScores ScoreInstances(const std::vector<int>& truth, const std::vector<int>& predicted, double tolerance = 0.1);

}  // namespace phenorig::traits
