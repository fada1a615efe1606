// The leaflets of a compound leaf (soybean's trifoliates, palmate leaves): they share the end of
// their petiole and part from each other only a few millimetres out, too late for the level-set
// tree to see them as branches. Each leaflet has a tip of its own: a peak of the distance from
// where the leaf's flat part begins, over the leaf's cells. Peaks are found by persistence (the
// ToMATo rule of Chazal et al. 2013): descending from the farthest cells, two peaks meet at a
// saddle, and the lower is a leaflet of its own when it stands at least `persistence` above it;
// a simple leaf, however broad, has one peak that high. Each cell then climbs to the highest of
// its neighbours until it reaches a top, and belongs to that top's leaflet.
#pragma once
#include <vector>

#include "organ_segmentation.hpp"

namespace phenorig::traits {

// organ_of_node is the segmentation's organ of each node; leaflets beyond the first, and a
// petiole found inside a leaf (its thin cells before the first flat one, petiole_min_length_m or
// more), are new organs appended to s.organs.
void SplitLeaflets(OrganSegmentation& s, std::vector<int>& organ_of_node, const OrganOptions& options);

}  // namespace phenorig::traits
