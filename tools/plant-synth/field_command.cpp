#include "field_command.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "field.hpp"
#include "traits/io/cloud_io.hpp"

namespace phenorig::synth {

namespace {

struct FieldArgs {
  FieldSpec spec;
  SampleOptions sample;
  std::vector<int> soil_rgb;
  std::string out;
};

int RunField(FieldArgs& a) {
  if (a.soil_rgb.size() == 3)
    for (int c = 0; c < 3; ++c) a.spec.soil_rgb[c] = static_cast<uint8_t>(a.soil_rgb[c]);
  a.sample.seed = a.spec.seed;
  auto field = GenerateField(a.spec);
  if (!field) {
    std::cerr << "plant-synth field: " << field.error().message << "\n";
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec) {
    std::cerr << "plant-synth field: cannot create " << a.out << ": " << ec.message() << "\n";
    return 1;
  }
  const traits::Cloud cloud = SampleField(*field, a.sample);
  traits::PlyExtras integers;
  integers.integer_fields = {"instance", "ground", "organ", "classification"};
  for (const auto& [name, ok] : {std::pair<std::string, Result<void>>{"field.ply", traits::WritePly(a.out + "/field.ply", cloud, integers)},
                                 {"field.las", traits::WriteCloud(a.out + "/field.las", cloud)}})
    if (!ok) {
      std::cerr << "plant-synth field: " << name << ": " << ok.error().message << "\n";
      return 1;
    }
  std::ofstream(a.out + "/plots.geojson") << FieldPlotMap(*field).dump(1) << "\n";
  std::ofstream(a.out + "/truth.json") << FieldTruth(*field).dump(2) << "\n";
  std::cout << "plant-synth field: " << field->truth.size() << " " << a.spec.species << " plants (" << a.spec.stage << ") in "
            << a.spec.plots << " plot(s), " << cloud.size() << " points -> " << a.out << "\n";
  return 0;
}

}  // namespace

std::function<int()> AddFieldCommand(CLI::App& app) {
  auto args = std::make_shared<FieldArgs>();
  FieldSpec& s = args->spec;
  CLI::App* f = app.add_subcommand("field", "A field: rows of plants over sloped soil, with a plot map and per-plant truth");
  f->add_option("--species", s.species, "soybean, cotton, wheat, maize, sorghum or brassica")->capture_default_str();
  f->add_option("--stage", s.stage, "V1..V12; R1..R6 for soybean and brassica")->capture_default_str();
  f->add_option("--plots", s.plots, "Plots side by side")->capture_default_str();
  f->add_option("--rows", s.rows, "Rows per plot")->capture_default_str();
  f->add_option("--plants-per-row", s.plants_per_row, "Plants in each row")->capture_default_str();
  f->add_option("--row-spacing", s.row_spacing_m, "Between rows, metres")->capture_default_str();
  f->add_option("--plant-spacing", s.plant_spacing_m, "Between plants in a row, metres")->capture_default_str();
  f->add_option("--jitter", s.jitter_m, "Each plant's random offset from its place, metres")->capture_default_str();
  f->add_option("--slope", s.slope_deg, "Soil slope along the rows, degrees")->capture_default_str();
  f->add_option("--relief", s.relief_m, "Micro-relief amplitude, metres")->capture_default_str();
  f->add_option("--soil-rgb", args->soil_rgb, "The soil's colour, three values 0-255")->expected(3);
  f->add_option("--epsg", s.epsg, "The UTM CRS of the map and the cloud")->capture_default_str();
  f->add_option("--seed", s.seed, "Every random choice follows from it")->capture_default_str();
  f->add_option("--density", args->sample.density_per_m2, "Points per square metre of surface")->capture_default_str();
  f->add_option("--noise", args->sample.noise_m, "Gaussian noise per axis, metres")->capture_default_str();
  f->add_option("--outliers", args->sample.outlier_fraction, "Extra uniform outliers, as a fraction of the points")->capture_default_str();
  f->add_option("--holes", args->sample.holes, "Occlusion holes per plant and in the soil")->capture_default_str();
  f->add_option("--out", args->out, "Folder for field.ply, field.las, plots.geojson and truth.json")->required();
  f->footer("field.ply carries integer fields instance (-1 soil), ground (1 soil), organ and classification\n"
            "(2 ground, 1 plant, 7 noise); field.las the same classification; truth.json each plant's\n"
            "position, height above the soil, cotyledon node height, leaf count, leaf area and biomass.");
  return [f, args]() { return f->parsed() ? RunField(*args) : -1; };
}

}  // namespace phenorig::synth
