// Seeds a data folder with a short season for the dashboard's tests: three plants of two
// genotypes, each scanned on days 14, 21 and 28 after sowing with known trait values, as the
// daemon's jobs would have stored them. Run before phenorigd opens the folder.
//   browser-seed DATA_DIR
#include <SQLiteCpp/SQLiteCpp.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "store/database.hpp"

int main(int argc, char** argv) {
  using namespace phenorig;
  if (argc != 2) {
    std::cerr << "usage: browser-seed DATA_DIR\n";
    return 2;
  }
  const std::string data = argv[1];
  std::filesystem::create_directories(data);
  auto db = store::Database::Open(data + "/database.sqlite");
  if (!db) return std::cerr << db.error().message << "\n", 1;
  struct SeedPlant {
    const char* id;
    const char* genotype;
    double scale;  // this plant's heights relative to its genotype's
  };
  const SeedPlant plants[] = {{"S-W82-1", "Williams 82", 1.0}, {"S-W82-2", "Williams 82", 1.1}, {"S-PI-1", "PI 416937", 0.8}};
  SQLite::Database raw(data + "/database.sqlite", SQLite::OPEN_READWRITE);
  for (const SeedPlant& p : plants) {
    if (auto ok = (*db)->AddPlant({p.id, "", p.genotype, "well-watered", "", "2026-11-02", "V3", "season-a"}); !ok)
      return std::cerr << ok.error().message << "\n", 1;
    for (int week = 2; week <= 4; ++week) {
      auto scan = (*db)->CreateScan(p.id, "V3", "", 36, store::ScanState::kStored);
      if (!scan) return std::cerr << scan.error().message << "\n", 1;
      const double height = p.scale * 0.05 * week, volume = p.scale * 0.001 * week * week;
      if (auto ok = (*db)->StoreTraits(*scan, {}, {{"plant_height_m", {height, "m"}}, {"convex_hull_volume_m3", {volume, "m3"}}}); !ok)
        return std::cerr << ok.error().message << "\n", 1;
      char date[32];
      std::snprintf(date, sizeof date, "2026-11-%02dT10:00:00Z", 2 + 7 * week);
      SQLite::Statement q(raw, "UPDATE scans SET created_utc = ?, updated_utc = ? WHERE id = ?");
      q.bind(1, date);
      q.bind(2, date);
      q.bind(3, static_cast<int64_t>(*scan));
      q.exec();
    }
  }
  std::printf("seeded %s: 3 plants, 9 scans\n", data.c_str());
  return 0;
}
