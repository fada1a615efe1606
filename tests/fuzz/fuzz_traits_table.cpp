// libFuzzer target over the traits tables `phenorig model` reads (a CSV with a header line, or
// the long export widened to one column per trait): every table returned is consistent; every
// refusal is one printable line that names the file.
#include <stddef.h>
#include <stdint.h>

#include "parser_contracts.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (!phenorig::fuzzing::TraitsTableContractHolds({reinterpret_cast<const char*>(data), size})) __builtin_trap();
  return 0;
}
