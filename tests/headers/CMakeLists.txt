# Every public core header compiles on its own (and twice in one file), the umbrella
# <enmpc/enmpc.hpp> compiles alone without exceptions or RTTI, and enmpc.h compiles as C99.
# A header that needs an include it does not make fails the build of this object library.
file(GLOB_RECURSE core_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/enmpc/*.hpp)
set(sources "")
foreach(header IN LISTS core_headers)
  string(MAKE_C_IDENTIFIER ${header} name)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/${name}.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include <${header}>\n#include <${header}>\n")
  list(APPEND sources ${source})
endforeach()
add_library(enmpc_header_check OBJECT ${sources})
target_link_libraries(enmpc_header_check PRIVATE enmpc::core)

file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/umbrella_alone.cpp
     CONTENT "#include <enmpc/enmpc.hpp>\nint main() { return enmpc::kSwitchStateCount == 8 ? 0 : 1; }\n")
add_executable(enmpc_umbrella_alone ${CMAKE_CURRENT_BINARY_DIR}/umbrella_alone.cpp)
target_link_libraries(enmpc_umbrella_alone PRIVATE enmpc::core)
target_compile_options(enmpc_umbrella_alone PRIVATE -fno-exceptions -fno-rtti -Werror)
add_test(NAME header_umbrella_alone COMMAND enmpc_umbrella_alone)

file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/c_header_alone.c
     CONTENT "#include <enmpc/enmpc.h>\n#include <enmpc/enmpc.h>\nint enmpc_c_header_alone;\n")
add_library(enmpc_c_header_check OBJECT ${CMAKE_CURRENT_BINARY_DIR}/c_header_alone.c)
target_include_directories(enmpc_c_header_check PRIVATE ${PROJECT_SOURCE_DIR}/include)
set_target_properties(enmpc_c_header_check PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_compile_options(enmpc_c_header_check PRIVATE -Wall -Wextra -Werror -pedantic)

# The umbrella names every core header (a new one must be added to it).
add_test(NAME header_umbrella_complete
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/umbrella_complete.cmake)
