// libFuzzer target over a cloud reader: the bytes are a whole file in the format of
// PHENORIG_FUZZ_EXT (".ply", ".pcd", ".las" or ".xyz"), read as `phenorig traits` reads a file. A
// crash, hang, sanitizer report or allocation over the limit fails; so does a broken contract
// (parser_contracts.hpp).
#include <stddef.h>
#include <stdint.h>

#include "parser_contracts.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (!phenorig::fuzzing::CloudContractHolds(PHENORIG_FUZZ_EXT, {reinterpret_cast<const char*>(data), size})) __builtin_trap();
  return 0;
}
