# core/: freestanding controller logic. Built without exceptions and RTTI on the host too, so
# what the MCU image needs is proven on every build, not only the cross one.
add_library(fw_core STATIC
  core/register_bank.cpp core/motion.cpp core/trigger_plan.cpp core/controller.cpp core/modbus_slave.cpp core/rtu_framer.cpp core/ds18b20.cpp)
target_include_directories(fw_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fw_core PUBLIC phenorig_common)
target_compile_options(fw_core PRIVATE -fno-exceptions -fno-rtti)

if(PHENORIG_FUZZ)
  return()
endif()

add_library(fw_server STATIC ports/server/modbus_server.cpp)
target_link_libraries(fw_server PUBLIC fw_core PkgConfig::MODBUS tl::expected)

add_library(fw_sim STATIC ports/sim/sim_board.cpp ports/sim/sim_rig.cpp)
target_link_libraries(fw_sim PUBLIC fw_server)
add_executable(turntable-sim ports/sim/turntable_sim_main.cpp)
target_link_libraries(turntable-sim PRIVATE fw_sim CLI11::CLI11)

find_package(Threads REQUIRED)
# The Linux port's air sensors (1-wire sysfs, I2C), a library of their own so tests reach them without GPIO.
add_library(fw_linux_climate STATIC ports/linux/climate_sensors.cpp)
target_include_directories(fw_linux_climate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ports/linux)
target_link_libraries(fw_linux_climate PUBLIC fw_core Threads::Threads)
add_executable(turntable-linux ports/linux/turntable_linux_main.cpp ports/linux/gpio_board.cpp)
target_link_libraries(turntable-linux PRIVATE fw_server fw_linux_climate PkgConfig::GPIOD CLI11::CLI11 tomlplusplus::tomlplusplus Threads::Threads)

if(PHENORIG_MCU)
  find_program(ARM_GXX arm-none-eabi-g++)
  if(ARM_GXX)
    include(ExternalProject)
    ExternalProject_Add(turntable-fw-mcu
      SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/ports/mcu
      BINARY_DIR ${CMAKE_BINARY_DIR}/mcu-build
      CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/ports/mcu/arm-none-eabi.cmake
                 -DPHENORIG_ROOT=${CMAKE_SOURCE_DIR} -DMCU_OUTPUT_DIR=${CMAKE_BINARY_DIR}/mcu
                 -DCMAKE_BUILD_TYPE=MinSizeRel
      BUILD_ALWAYS ON
      INSTALL_COMMAND "")
  else()
    message(STATUS "arm-none-eabi-g++ not found: the MCU image is not built")
  endif()
endif()
