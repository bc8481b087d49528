# Cross toolchain for the bare-metal Cortex-M images (embedded/, docs/EMBEDDED.md): Debian's
# gcc-arm-none-eabi with newlib. ENMPC_CPU picks the core: cortex-m7 (FPv5-D16, double-precision
# FPU) or cortex-m4f (FPv4-SP-D16, single-precision FPU; double is done in software).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # no startup code for test programs

set(ENMPC_CPU "cortex-m7" CACHE STRING "cortex-m7 or cortex-m4f")
if(ENMPC_CPU STREQUAL "cortex-m7")
  set(cpu_flags "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb")
elseif(ENMPC_CPU STREQUAL "cortex-m4f")
  set(cpu_flags "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb")
else()
  message(FATAL_ERROR "ENMPC_CPU must be cortex-m7 or cortex-m4f (got ${ENMPC_CPU})")
endif()
# No FMA contraction: the same roundings as the host build, so decisions agree bit for bit.
set(CMAKE_C_FLAGS_INIT "${cpu_flags} -ffp-contract=off -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${cpu_flags} -ffp-contract=off -ffunction-sections -fdata-sections \
-fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -fno-unwind-tables \
-fno-asynchronous-unwind-tables")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${cpu_flags}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
