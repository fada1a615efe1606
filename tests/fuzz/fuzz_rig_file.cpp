// libFuzzer target over the rig-file loader: toml++ behind our size and nesting bounds, the
// strict reader and every Check(). Loaded, or refused with one line naming the file.
#include <stddef.h>
#include <stdint.h>

#include "parser_contracts.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (!phenorig::fuzzing::RigFileContractHolds({reinterpret_cast<const char*>(data), size})) __builtin_trap();
  return 0;
}
