add_executable(gen-registers-md gen-registers-md/gen_registers_md.cpp)
target_link_libraries(gen-registers-md PRIVATE phenorig_common)
# common/REGISTERS.md is regenerated whenever the register table changes.
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/registers_md.stamp
  COMMAND gen-registers-md ${CMAKE_SOURCE_DIR}/common/REGISTERS.md
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_BINARY_DIR}/registers_md.stamp
  DEPENDS gen-registers-md ${CMAKE_SOURCE_DIR}/common/register_map.def
  COMMENT "Generating common/REGISTERS.md")
add_custom_target(registers_md ALL DEPENDS ${CMAKE_BINARY_DIR}/registers_md.stamp)
