# libFuzzer targets for the input readers and the config parser (issue 7). Configure a separate build with
#   CXX=clang++ cmake -S . -B build-fuzz -DBSGEN_FUZZ=ON -DBSGEN_BUILD_TESTS=OFF -DBSGEN_BUILD_BENCH=OFF
# (scripts/fuzz does this and runs every target for a bounded time). The whole build is instrumented for coverage
# (fuzzer-no-link) and ASan/UBSan, so that a finding inside the library is seen; only the targets link libFuzzer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BSGEN_FUZZ needs clang with libFuzzer (Debian: clang, libclang-rt-14-dev); "
                      "configure with CXX=clang++")
endif()

set(BSGEN_FUZZ_COMPILE_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                             -fno-omit-frame-pointer -g)
# This file runs before the top-level file creates its targets: setting the top directory's properties reaches
# bsgen_lib, bsgen_cli, the CLI and the tests alike.
set_property(DIRECTORY ${CMAKE_SOURCE_DIR} APPEND PROPERTY COMPILE_OPTIONS ${BSGEN_FUZZ_COMPILE_FLAGS})
set_property(DIRECTORY ${CMAKE_SOURCE_DIR} APPEND PROPERTY LINK_OPTIONS -fsanitize=address,undefined)

# The targets are defined at the end of the top-level file, where bsgen_lib, bsgen_cli and the imported package
# targets they depend on exist.
function(bsgen_add_fuzz_targets)
  set(dir ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  # The single-reader targets link only the readers and what they use, so they build (and can run) long before the
  # whole instrumented library has; the pipeline and config targets need all of it.
  set(src ${CMAKE_SOURCE_DIR}/src/bsgen)
  file(GLOB core_sources CONFIGURE_DEPENDS ${src}/core/*.cpp)
  # The Gmsh reader is split over io/gmsh*.cpp.
  file(GLOB gmsh_sources CONFIGURE_DEPENDS ${src}/io/gmsh*.cpp)
  add_library(bsgen_fuzz_readers STATIC
              ${core_sources} ${src}/io/atomic_file.cpp ${src}/io/text_reader.cpp ${src}/io/fort14.cpp
              ${src}/io/fort15.cpp ${src}/io/fort17.cpp ${gmsh_sources} ${src}/mesh/boundary.cpp
              ${src}/mesh/ocean_mesh.cpp ${src}/mesh/topology.cpp ${src}/mesh/validate.cpp
              ${src}/mesh/segment_repair.cpp ${src}/geometry/projection.cpp)
  target_include_directories(bsgen_fuzz_readers PUBLIC ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(bsgen_fuzz_readers PUBLIC fmt::fmt)
  target_compile_definitions(bsgen_fuzz_readers PUBLIC _USE_MATH_DEFINES)
  # The pipeline target: loading, projection and the `bsgen info` report on top of the readers.
  add_library(bsgen_fuzz_pipeline STATIC
              ${src}/io/load_mesh.cpp ${src}/report/mesh_info.cpp
              ${src}/fields/size_field.cpp ${src}/fields/scalar_grid.cpp ${src}/fields/harmonic_extension.cpp ${src}/metrics/cfl.cpp
              ${src}/metrics/quality.cpp)
  target_link_libraries(bsgen_fuzz_pipeline PUBLIC bsgen_fuzz_readers nlohmann_json::nlohmann_json
                                                   OpenMP::OpenMP_CXX)
  # config: the real `generate` options (bsgen_cli, hence the whole library); config_toml: CLI11's TOML reader
  # alone, into options of the same types and checks, for when the whole instrumented library is too slow to build.
  set(BSGEN_FUZZ_TARGETS fort14 fort15 fort17 gmsh mesh_pipeline config config_toml)
  foreach(name IN LISTS BSGEN_FUZZ_TARGETS)
    add_executable(${name}_fuzz ${dir}/${name}_fuzz.cpp)
    if(name STREQUAL "config")
      target_link_libraries(${name}_fuzz PRIVATE bsgen_cli)
    elseif(name STREQUAL "config_toml")
      target_link_libraries(${name}_fuzz PRIVATE CLI11::CLI11)
      target_include_directories(${name}_fuzz PRIVATE ${CMAKE_SOURCE_DIR}/src)
    elseif(name STREQUAL "mesh_pipeline")
      target_link_libraries(${name}_fuzz PRIVATE bsgen_fuzz_pipeline)
    else()
      target_link_libraries(${name}_fuzz PRIVATE bsgen_fuzz_readers)
    endif()
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    set_target_properties(${name}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endforeach()
  add_custom_target(bsgen_fuzz_targets)
  foreach(name IN LISTS BSGEN_FUZZ_TARGETS)
    add_dependencies(bsgen_fuzz_targets ${name}_fuzz)
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL bsgen_add_fuzz_targets)
