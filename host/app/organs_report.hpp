// The organs of a plant as organs.json and as CSV (one row per leaf): the keys scripts and the
// dashboard read.
#pragma once
#include <nlohmann/json.hpp>

#include <string>

#include "traits/organs/organ_segmentation.hpp"
#include "traits/organs/organ_traits.hpp"

namespace phenorig::app {

nlohmann::ordered_json OrgansJson(const traits::OrganTraits& t, const traits::OrganSegmentation& s,
                                  const traits::OrganOptions& options, const std::string& species);
std::string LeavesCsv(const traits::OrganTraits& t);

}  // namespace phenorig::app
