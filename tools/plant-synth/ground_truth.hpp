// The plant's ground truth, computed from its mesh alone (no sampling): what the trait engine
// should find on a perfect cloud of it, under the trait engine's own key names.
#pragma once
#include <nlohmann/json.hpp>

#include "plant.hpp"

namespace phenorig::synth {

// plant_height_m, plant_length_m, plant_width_m (along and across the principal axis of the
// area-weighted top view, exactly integrated over the triangles), centroid_height_m (area-weighted),
// convex_hull_volume_m3 and _area_m2, top and side convex hull areas, leaf_count, tiller_count,
// leaf_area_total_m2, and each leaf's length, width, area and angle.
nlohmann::ordered_json GroundTruth(const Plant& plant);

}  // namespace phenorig::synth
