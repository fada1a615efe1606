// The wheat paper's organ segmentation as a baseline (Duan et al. 2016): the cloud on a grid at
// one octree level, cells holding too few points dropped (so that thin, sparsely sampled joints
// part), the connected components of the rest, then merged by topology: a component too small to
// be an organ joins the component it touches most, a long thin one is a stem, the others are
// leaves. The paper merged by hand; this merges by those rules, for comparison with the
// geodesic level-set tree (tools/bench/bench_organs.sh). Organs part only where the scan left a
// gap between them: on an evenly sampled plant, whose leaves meet their petioles, the whole plant
// is one component.
#pragma once
#include "organ_evaluation.hpp"
#include "traits/cloud.hpp"

namespace phenorig::traits {

struct OctreeBaselineOptions {
  double cell_m = 0.004;     // the octree level's cell edge
  int min_points = 3;        // a cell with fewer is empty
  int min_organ_cells = 25;  // a component of fewer cells is merged into its neighbour
};

// Per point: organ class (stem, leaf, other) and instance (-1 for points in dropped cells).
LabelledPoints OctreeBaseline(const Cloud& cloud, const OctreeBaselineOptions& options = {});

}  // namespace phenorig::traits
