// The phyllochron and leaf elongation from weekly scans on thermal time (Duan et al. 2016
// followed wheat this way with a hand-read logger): the Haun stage of each scan against its
// degree-days since sowing is a straight line whose slope is leaves per degree-day; the
// phyllochron is its inverse, in degree-days per leaf (standard error by the delta method,
// se(b) / b^2). A leaf's elongation rate is the length it gained between two scans over the
// degree-days between them, leaf by leaf (by its rank on the main stem, which stays with the
// leaf from scan to scan where the instance numbers do not).
#pragma once
#include <vector>

#include "util/result.hpp"

namespace phenorig::analysis {

struct PhyllochronFit {
  size_t n = 0;
  double slope_leaves_per_cd = 0, slope_std_error = 0;
  double phyllochron_cd = 0, phyllochron_std_error = 0;
  double intercept = 0, r2 = 0;
};

// Needs three scans or more with a rising Haun stage.
Result<PhyllochronFit> FitPhyllochron(const std::vector<double>& gdd, const std::vector<double>& haun_stage);

struct LeafObservation {
  int rank = 0;       // on the main stem
  double gdd = 0;     // the scan's degree-days since sowing
  double length_m = 0;
};

struct ElongationRate {
  int rank = 0;
  double from_gdd = 0, to_gdd = 0;
  double rate_mm_per_cd = 0;
};

// Between each two consecutive scans of each rank, oldest first.
std::vector<ElongationRate> LeafElongation(std::vector<LeafObservation> observations);

}  // namespace phenorig::analysis
