// A segmentation against labelled truth: semantic IoU per class and leaf instances matched one
// to one at IoU >= 0.5 (precision, recall, F-score, mean IoU), on the predicted cloud's points,
// each taking the label of the nearest truth point. The two clouds need not be the same points
// (a reconstruction against the sampled true plant).
#pragma once
#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace phenorig::traits {

struct LabelledPoints {
  std::vector<Eigen::Vector3f> xyz;
  std::vector<int> organ;     // OrganClass codes; empty when the labels carry no class
  std::vector<int> instance;  // -1 none
};

struct InstanceScores {
  int truth = 0, predicted = 0, matched = 0;
  double precision = 0, recall = 0, f_score = 0, mean_iou = 0;  // mean over matched pairs
  std::vector<std::pair<int, int>> pairs;                       // predicted, truth instance
};

struct OrganEvaluation {
  std::map<std::string, double> semantic_iou;  // by class name; only classes either side has
  InstanceScores instances;
  bool instances_only = false;                 // the truth has no classes: every instance is compared
  size_t points_unmatched = 0;                 // predicted points with no truth point within match_radius_m
  std::vector<std::string> notes;
};

OrganEvaluation EvaluateOrgans(const LabelledPoints& predicted, const LabelledPoints& truth, double match_radius_m = 0.005);

}  // namespace phenorig::traits
