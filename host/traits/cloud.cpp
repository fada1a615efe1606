#include "cloud.hpp"

namespace phenorig::traits {

namespace {
template <class T>
void Compact(std::vector<T>& v, const std::vector<bool>& keep) {
  if (v.empty()) return;
  size_t out = 0;
  for (size_t i = 0; i < v.size(); ++i)
    if (keep[i]) v[out++] = v[i];
  v.resize(out);
}
}  // namespace

void Cloud::Filter(const std::vector<bool>& keep) {
  Compact(xyz, keep);
  Compact(rgb, keep);
  Compact(normals, keep);
  for (auto& [name, values] : scalars) Compact(values, keep);
}

}  // namespace phenorig::traits
