cmake_minimum_required(VERSION 3.25)
# C as well as C++: PCL's CMake config needs a C compiler enabled.
project(phenorig VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra)

option(PHENORIG_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)
option(PHENORIG_MCU "Build the Cortex-M firmware image when arm-none-eabi-gcc is present" ON)

find_package(PkgConfig REQUIRED)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)
find_package(tl-expected REQUIRED)

if(PHENORIG_FUZZ)
  # A clang build of the firmware core and its fuzz targets only.
  add_subdirectory(common)
  add_subdirectory(firmware)
  add_subdirectory(tests/fuzz)
  return()
endif()

find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
# libgpiodcxx must be linked together with libgpiod.
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiodcxx libgpiod)
find_package(GTest REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PCL 1.13 REQUIRED COMPONENTS common io surface sample_consensus segmentation)
find_package(CGAL 5.5 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(SQLiteCpp REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
pkg_check_modules(LIBCAMERA REQUIRED IMPORTED_TARGET libcamera)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_subdirectory(common)
add_subdirectory(firmware)

add_subdirectory(host)
add_subdirectory(tools)
enable_testing()
add_subdirectory(tests)
