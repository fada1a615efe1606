# The controller core as a Cortex-M4 image (an STM32F401-class board). Linked with -nostdlib, so
# any use of malloc, operator new or exception support is an undefined symbol and fails the link;
# a post-link scan of the symbol table double-checks.
cmake_minimum_required(VERSION 3.25)
project(turntable_fw_mcu CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(FW ${PHENORIG_ROOT}/firmware)
add_executable(turntable-fw.elf
  ${FW}/core/register_bank.cpp ${FW}/core/motion.cpp ${FW}/core/trigger_plan.cpp
  ${FW}/core/controller.cpp ${FW}/core/modbus_slave.cpp ${FW}/core/rtu_framer.cpp ${FW}/core/ds18b20.cpp
  startup.cpp board.cpp freestanding.cpp)
target_include_directories(turntable-fw.elf PRIVATE ${FW} ${PHENORIG_ROOT}/common ${CMAKE_CURRENT_SOURCE_DIR})
set(CPU -mcpu=cortex-m4 -mthumb -mfloat-abi=soft)
target_compile_options(turntable-fw.elf PRIVATE ${CPU} -ffreestanding -fno-exceptions -fno-rtti
  -fno-threadsafe-statics -fno-use-cxa-atexit -ffunction-sections -fdata-sections -Wall -Wextra)
target_link_options(turntable-fw.elf PRIVATE ${CPU} -nostdlib -Wl,--gc-sections
  -T${CMAKE_CURRENT_SOURCE_DIR}/stm32f401.ld -Wl,-Map=${MCU_OUTPUT_DIR}/turntable-fw.map)
target_link_libraries(turntable-fw.elf PRIVATE gcc)
set_target_properties(turntable-fw.elf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${MCU_OUTPUT_DIR})
add_custom_command(TARGET turntable-fw.elf POST_BUILD
  COMMAND ${CMAKE_COMMAND} -DNM=arm-none-eabi-nm -DELF=$<TARGET_FILE:turntable-fw.elf>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake
  COMMAND arm-none-eabi-size $<TARGET_FILE:turntable-fw.elf>)
