# Built only in the clang fuzz configuration (-DPHENORIG_FUZZ=ON); tools/test.sh runs it for a
# bounded time over the corpus in corpus/modbus_pdu.
add_executable(fuzz_modbus_pdu fuzz_modbus_pdu.cpp)
target_include_directories(fuzz_modbus_pdu PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
target_link_libraries(fuzz_modbus_pdu PRIVATE fw_core)
# vptr checks need RTTI, which the freestanding core is built without.
set(FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined)
target_compile_options(fuzz_modbus_pdu PRIVATE ${FUZZ_FLAGS})
target_link_options(fuzz_modbus_pdu PRIVATE ${FUZZ_FLAGS})
# The core library itself is instrumented too, so coverage guides the fuzzer through it.
target_compile_options(fw_core PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr)
