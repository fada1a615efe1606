// The growth law's command-line options, shared by plant-synth and rig-sim: a plant grown to a
// thermal time along known leaf appearance and height curves, instead of to a stage.
#pragma once
#include <CLI/CLI.hpp>

#include "plant.hpp"

namespace phenorig::synth {

inline void AddGrowthLawOptions(CLI::App& app, GrowthLaw& law) {
  app.add_option("--thermal-time", law.thermal_time_cd,
                 "Grow a wheat, maize or sorghum plant to this thermal time since sowing (degree-days) along the law below, "
                 "instead of to --stage")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--phyllochron", law.phyllochron_cd, "The law: degree-days between one leaf's appearance and the next's")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--height-max", law.height_max_m, "The law's height curve, a logistic: its final height, metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--height-rate", law.height_rate_per_cd, "... its rate, per degree-day")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--height-mid", law.height_mid_cd, "... and its inflection, degree-days since sowing")->capture_default_str();
}

}  // namespace phenorig::synth
