// libFuzzer target over the plant registry's CSV import (`phenorig plants import`, POST
// /api/plants/import): every plant returned passes CheckPlant; every refusal is one printable
// line that names the upload.
#include <stddef.h>
#include <stdint.h>

#include "parser_contracts.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (!phenorig::fuzzing::PlantsCsvContractHolds({reinterpret_cast<const char*>(data), size})) __builtin_trap();
  return 0;
}
