# Built only in the clang fuzz configuration (-DPHENORIG_FUZZ=ON); tools/fuzz.sh runs each target
# for a bounded time over its corpus in corpus/<target>.
set(FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

# The firmware: vptr checks need RTTI, which the freestanding core is built without.
add_executable(fuzz_modbus_pdu fuzz_modbus_pdu.cpp)
target_include_directories(fuzz_modbus_pdu PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
target_link_libraries(fuzz_modbus_pdu PRIVATE fw_core)
target_compile_options(fuzz_modbus_pdu PRIVATE ${FUZZ_FLAGS} -fno-sanitize=vptr)
target_link_options(fuzz_modbus_pdu PRIVATE ${FUZZ_FLAGS} -fno-sanitize=vptr)
# The core library itself is instrumented too, so coverage guides the fuzzer through it.
target_compile_options(fw_core PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr)

# The host's parsers, built from their sources with the same instrumentation: the cloud readers,
# the rig-file loader, the plant CSV import, the traits tables of the models.
set(H ${CMAKE_SOURCE_DIR}/host)
add_library(fuzz_host_parsers STATIC
  ${H}/util/result.cpp ${H}/util/toml_reader.cpp ${H}/util/atomic_file.cpp
  ${H}/traits/cloud.cpp ${H}/traits/io/cloud_io.cpp ${H}/traits/io/ply_header.cpp ${H}/traits/io/ply_reader.cpp
  ${H}/traits/io/pcd_reader.cpp ${H}/traits/io/mapped_file.cpp ${H}/traits/io/text_cloud.cpp
  ${H}/traits/io/las_reader.cpp ${H}/traits/io/las_writer.cpp
  ${H}/plc/endpoint.cpp ${H}/plc/register_profile.cpp ${H}/rig/rig_file.cpp
  ${H}/store/plant_fields.cpp ${H}/analysis/data_table.cpp)
target_include_directories(fuzz_host_parsers PUBLIC ${H} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fuzz_host_parsers PUBLIC phenorig_common tl::expected Eigen3::Eigen PkgConfig::MODBUS
  PRIVATE tomlplusplus::tomlplusplus)
target_compile_options(fuzz_host_parsers PRIVATE -fsanitize=fuzzer-no-link,address,undefined)

foreach(format ply pcd xyz las)
  add_executable(fuzz_cloud_${format} fuzz_cloud.cpp)
  target_compile_definitions(fuzz_cloud_${format} PRIVATE PHENORIG_FUZZ_EXT=".${format}")
  target_link_libraries(fuzz_cloud_${format} PRIVATE fuzz_host_parsers)
  target_compile_options(fuzz_cloud_${format} PRIVATE ${FUZZ_FLAGS})
  target_link_options(fuzz_cloud_${format} PRIVATE ${FUZZ_FLAGS})
endforeach()
foreach(target fuzz_rig_file fuzz_plants_csv fuzz_traits_table)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE fuzz_host_parsers)
  target_compile_options(${target} PRIVATE ${FUZZ_FLAGS})
  target_link_options(${target} PRIVATE ${FUZZ_FLAGS})
endforeach()
