# The register map and wire codes, shared by firmware and host (freestanding headers).
add_library(phenorig_common INTERFACE)
target_include_directories(phenorig_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
