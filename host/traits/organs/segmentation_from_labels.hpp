// A segmentation from per-point organ labels found by another method (the octree baseline of
// Duan et al. 2016), in the form the organ traits are measured from, so that every leaf and stem
// trait is computed the same way whichever method found the organs. Stems come first (the one
// reaching lowest is the main stem), then leaves; each leaf hangs off the main stem at its point
// nearest that stem.
#pragma once
#include "organ_evaluation.hpp"
#include "organ_segmentation.hpp"

namespace phenorig::traits {

OrganSegmentation SegmentationFromLabels(const Cloud& cloud, const LabelledPoints& labels, const GraphOptions& graph = {});

}  // namespace phenorig::traits
