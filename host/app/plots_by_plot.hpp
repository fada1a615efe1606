// `phenorig plots` on a LAS larger than memory: the file is mapped, each point is placed in the
// plots whose box (grown by a margin for the ground's context) holds it, and the plots are then
// read, grounded and measured one at a time, each in memory only while it is measured.
#pragma once
#include "plot_measure.hpp"
#include "traits/io/las.hpp"

namespace phenorig::app {

// `points` is the LAS named a.cloud, mapped. plots.ply (with --out) holds the points inside the
// plots, plot after plot, with their plot, row, ground, height above the ground and roughness.
int RunPlotByPlot(const PlotsArgs& a, const traits::LasPoints& points);

}  // namespace phenorig::app
