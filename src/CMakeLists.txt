# One library per stage, in dependency order: a stage links only the stages before it, so
# the one-way architecture (core -> verify -> design -> robot -> sim -> tune -> campaign -> studies -> report
# -> config) is enforced by the link graph rather than by convention.
function(ermcsi_stage name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  # Static by default; BUILD_SHARED_LIBS=ON makes shared libraries. Position-independent either
  # way, so the static libraries can go into a shared library or a Python module.
  add_library(ermcsi_${name} ${ARG_SOURCES})
  add_library(ermcsi::${name} ALIAS ermcsi_${name})
  set_target_properties(ermcsi_${name} PROPERTIES
    EXPORT_NAME ${name}                   # installed as ermcsi::<stage>, like the alias
    POSITION_INDEPENDENT_CODE ON
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  # GCC treats every global function of -fPIC code as replaceable at run time (semantic
  # interposition) and so will not inline or clone it; we never interpose our own functions.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(ermcsi_${name} PRIVATE -fno-semantic-interposition)
  endif()
  # include/ and the generated include/ermcsi/version.h are public; src/ (the stages' private
  # headers) stays private to the stage and is not installed.
  target_include_directories(ermcsi_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(ermcsi_${name} PUBLIC ${ARG_DEPS})
endfunction()

set(stages core verify design robot sim tune campaign studies report config)
set(ERMCSI_STAGES "")
foreach(stage IN LISTS stages)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
    list(APPEND ERMCSI_STAGES ${stage})
  endif()
endforeach()
set(ERMCSI_STAGES ${ERMCSI_STAGES} PARENT_SCOPE)

# The whole library as one target, as the users asked.
add_library(ermcsi INTERFACE)
add_library(ermcsi::ermcsi ALIAS ermcsi)
foreach(stage IN LISTS ERMCSI_STAGES)
  target_link_libraries(ermcsi INTERFACE ermcsi_${stage})
endforeach()
