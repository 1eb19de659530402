# Warnings, sanitizers and the one helper that every layer uses to declare its library.
add_library(pipescan_warnings INTERFACE)
target_compile_options(pipescan_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${PIPESCAN_WERROR}>:-Werror>
                       # GCC 12 reports std::string concatenation at -O3 as overlapping memcpy
                       # (GCC bug 105329, a false positive fixed in GCC 13).
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

# Nothing in pipescan reads errno after a maths call: without -fno-math-errno GCC must keep a scalar
# sqrt with a library call for negative inputs, and loops using it (the range detector's floor, the
# fits) cannot be vectorised. Results are the same (sqrt is correctly rounded either way).
add_compile_options(-fno-math-errno)

if(PIPESCAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# pipescan_add_layer(<name> [DEPS targets...] [PRIVATE_DEPS targets...])
# One static library per layer folder: sources are <layer>/src/**.cpp, public headers <layer>/include.
function(pipescan_add_layer name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(NOT sources)  # a layer of headers only so far
    add_library(pipescan_${name} INTERFACE)
    target_include_directories(pipescan_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(pipescan_${name} INTERFACE ${ARG_DEPS})
    add_library(pipescan::${name} ALIAS pipescan_${name})
    return()
  endif()
  add_library(pipescan_${name} STATIC ${sources})
  target_include_directories(pipescan_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(pipescan_${name} PUBLIC ${ARG_DEPS} PRIVATE pipescan_warnings ${ARG_PRIVATE_DEPS})
  set_target_properties(pipescan_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(pipescan::${name} ALIAS pipescan_${name})
endfunction()
