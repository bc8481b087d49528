# Bare-metal Cortex-M build (docs/EMBEDDED.md). On the host: the generator of the recorded-state
# tables (ENMPC's, the FCS-MPC's) and their checks. Cross (presets cortex-m7, cortex-m4f): the C interface as a static
# library, double and float, and one replay image per precision for QEMU's MPS2 boards.
if(NOT ENMPC_EMBEDDED)
  add_executable(enmpc_state_table make_state_table.cpp)
  target_link_libraries(enmpc_state_table PRIVATE enmpc::sim enmpc::c)
  target_include_directories(enmpc_state_table PRIVATE ${PROJECT_SOURCE_DIR}/bench)
  if(ENMPC_BUILD_TESTS)
    add_test(NAME embedded_state_table_current
             COMMAND enmpc_state_table --check ${CMAKE_CURRENT_SOURCE_DIR}/state_table.h)
  endif()
  add_executable(enmpc_fcs_mpc_state_table make_fcs_mpc_state_table.cpp)
  target_link_libraries(enmpc_fcs_mpc_state_table PRIVATE enmpc::sim enmpc::c)
  if(ENMPC_BUILD_TESTS)
    add_test(NAME embedded_fcs_mpc_state_table_current
             COMMAND enmpc_fcs_mpc_state_table --check
                     ${CMAKE_CURRENT_SOURCE_DIR}/fcs_mpc_state_table.h)
  endif()
  return()
endif()

# No heap: any reference to the allocator, from our code or pulled from a library, becomes an
# undefined __wrap_ symbol and the link fails.
set(no_heap malloc free calloc realloc _malloc_r _free_r _calloc_r _realloc_r _sbrk _sbrk_r
    _Znwj _Znaj _ZdlPv _ZdaPv _ZdlPvj _ZdaPvj)
list(TRANSFORM no_heap PREPEND "-Wl,--wrap=")

foreach(precision double float)
  add_library(enmpc_c_${precision} STATIC ${PROJECT_SOURCE_DIR}/src/capi/enmpc_c.cpp
              ${PROJECT_SOURCE_DIR}/src/capi/fcs_mpc_c.cpp)
  target_include_directories(enmpc_c_${precision} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_compile_options(enmpc_c_${precision} PRIVATE -O2)
  if(precision STREQUAL "float")
    target_compile_definitions(enmpc_c_${precision} PUBLIC ENMPC_C_FLOAT)
  endif()

  add_executable(enmpc_replay_${precision} replay.c startup.c)
  set_target_properties(enmpc_replay_${precision} PROPERTIES SUFFIX ".elf" LINKER_LANGUAGE C
    C_STANDARD 99 C_EXTENSIONS OFF)
  target_compile_options(enmpc_replay_${precision} PRIVATE -O2 -Wall -Wextra -Werror)
  target_include_directories(enmpc_replay_${precision} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(enmpc_replay_${precision} PRIVATE enmpc_c_${precision} m gcc)
  # The FCS-MPC's replay where the scalar is in hardware (not double on the M4F's
  # single-precision FPU, where its soft double would take minutes under QEMU).
  if(NOT (ENMPC_CPU STREQUAL "cortex-m4f" AND precision STREQUAL "double"))
    target_compile_definitions(enmpc_replay_${precision} PRIVATE ENMPC_REPLAY_FCS_MPC)
  endif()
  target_link_options(enmpc_replay_${precision} PRIVATE -nostartfiles
    -T${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld -Wl,--gc-sections
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/enmpc_replay_${precision}.map ${no_heap})
  set_property(TARGET enmpc_replay_${precision} APPEND PROPERTY LINK_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld)
endforeach()
