// How far the organ step's numbers move with the cloud's own errors: the parametric bootstrap
// (traits/measure/trait_uncertainty) with the plant segmented afresh in every draw. Each draw's
// leaves are matched to the scan's own by the points they share (intersection over union 0.5
// or more, so at most one match each way): a leaf's spread is over the draws that found it, and
// how many did says how stable the leaf itself is (one split or joined in some draws).
#pragma once
#include <nlohmann/json.hpp>

#include <functional>
#include <string>

#include "traits/cloud.hpp"
#include "traits/measure/trait_uncertainty.hpp"
#include "traits/organs/organ_segmentation.hpp"
#include "util/result.hpp"

namespace phenorig::app {

using OrganSegmenter = std::function<Result<traits::OrganSegmentation>(const traits::Cloud&)>;
// organs.json of a cloud and its segmentation (OrgansJson).
using OrganReport = std::function<nlohmann::ordered_json(const traits::Cloud&, const traits::OrganSegmentation&)>;

// The "uncertainty" block of organs.json: `plant` {trait: one SD, or null where fewer than two
// draws gave it} and `leaves` [{`instance`, `draws_matched`, and each numeric leaf trait's SD}]
// in the order of the scan's own leaves. Azimuths are taken about the scan's own (a leaf at
// 359 and 1 degrees is 2 apart, not 358).
Result<nlohmann::ordered_json> OrganUncertainty(const traits::Cloud& cloud, const traits::OrganSegmentation& own,
                                                const nlohmann::ordered_json& own_report, const traits::PerturbationModel& model,
                                                const OrganSegmenter& segment, const OrganReport& report);

}  // namespace phenorig::app
