cmake_minimum_required(VERSION 3.25)
project(bsgen VERSION 0.1.0 LANGUAGES CXX)

# Load-balancing-aware block-structured grids for ocean domains (Zint et al., IMR 2022).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BSGEN_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(BSGEN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BSGEN_BUILD_BENCH "Build the Google Benchmark programs" ON)
# A clean build of the library compiles in 40 % of the time as one translation unit per stage folder (the whole
# Release build on 2 cores: 391 s instead of 574 s); -DBSGEN_UNITY=OFF for quick rebuilds while editing one file.
option(BSGEN_UNITY "Unity build of the library and the CLI (one translation unit per stage folder)" ON)
option(BSGEN_PYTHON "The Python module `import bsgen` (python/; needs Debian's pybind11-dev and python3-dev)" ON)
option(BSGEN_FUZZ "libFuzzer targets in fuzz/ (clang; instruments the whole build with ASan/UBSan)" OFF)
if(BSGEN_FUZZ)
  add_subdirectory(fuzz)
endif()
set(BSGEN_MESH_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/meshes" CACHE PATH
    "Folder with the real ocean meshes used by end-to-end tests and benchmarks (env BSGEN_MESH_DIR overrides)")

add_compile_options(-Wall -Wextra)
if(BSGEN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The Python module is built for Debian's python3 (the one with numpy, xarray and pytest from scripts/install-deps),
# not whatever python3 comes first on PATH. It links the static libraries into a shared object, so they are
# compiled as position-independent code; -fno-semantic-interposition keeps the inlining of -fPIE (the executables'
# default), so the CLI's code and speed stay as they were.
set(BSGEN_WITH_PYTHON OFF)
if(BSGEN_PYTHON)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_Development.Module_FOUND AND pybind11_FOUND)
    set(BSGEN_WITH_PYTHON ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    add_compile_options(-fno-semantic-interposition)
  else()
    message(STATUS "bsgen: Python module off (needs pybind11-dev and python3-dev; scripts/install-deps installs them)")
  endif()
endif()

find_package(OpenMesh REQUIRED)
find_package(CGAL REQUIRED)
find_package(nanoflann REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(OpenMP REQUIRED)
# METIS ships no CMake config on Debian.
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
# Cairo draws the PNG pictures (draw/picture).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# NetCDF (C API) writes the UGRID grid.nc (output/ugrid).
pkg_check_modules(NETCDF REQUIRED IMPORTED_TARGET netcdf)
# MPI distributes the shallow-water solver (solve/distribution); only `bsgen simulate` initialises it.
find_package(MPI REQUIRED COMPONENTS CXX)

# The library: one folder per pipeline stage under src/bsgen, one algorithm per file.
file(GLOB_RECURSE BSGEN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/bsgen/*.cpp)
add_library(bsgen_lib STATIC ${BSGEN_SOURCES})
set_target_properties(bsgen_lib PROPERTIES OUTPUT_NAME bsgen)
target_include_directories(bsgen_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bsgen_lib PUBLIC OpenMeshCore fmt::fmt nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
                                PRIVATE CGAL::CGAL nanoflann::nanoflann ${METIS_LIBRARY} PkgConfig::CAIRO
                                        PkgConfig::NETCDF MPI::MPI_CXX)
target_include_directories(bsgen_lib PRIVATE ${METIS_INCLUDE_DIR})
target_compile_definitions(bsgen_lib PUBLIC _USE_MATH_DEFINES)
# The project version reaches the code through one file (core/version.cpp), outside the unity group.
set_source_files_properties(src/bsgen/core/version.cpp PROPERTIES COMPILE_DEFINITIONS BSGEN_VERSION="${PROJECT_VERSION}"
                                                                   SKIP_UNITY_BUILD_INCLUSION ON)
# The solver's vector rows (solve/shallow_water_rows.cpp): each lane must give the scalar code's bits, so no fused
# multiply-adds; std::sqrt without errno, and no trapping or rounding-mode assumptions (CGAL asks for
# -frounding-math), so that sqrt, divisions and selects become vector instructions. None of these changes a value.
set_source_files_properties(
  src/bsgen/solve/shallow_water_rows.cpp
  PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno;-fno-trapping-math;-fno-rounding-math"
             SKIP_UNITY_BUILD_INCLUSION ON)
if(BSGEN_UNITY)
  # One translation unit per stage folder (names private to a file only need to differ within its folder); CGAL's
  # files stay alone: merged, they would take most of the memory and none of the savings.
  set_target_properties(bsgen_lib PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  # Merged with the mesh folder, OpenMesh's VectorT copies draw a false -Wmaybe-uninitialized at -O1.
  target_compile_options(bsgen_lib PRIVATE -Wno-maybe-uninitialized)
  foreach(src ${BSGEN_SOURCES})
    get_filename_component(dir ${src} DIRECTORY)
    get_filename_component(stage ${dir} NAME)
    set_source_files_properties(${src} PROPERTIES UNITY_GROUP ${stage})
  endforeach()
  set_source_files_properties(src/bsgen/geometry/predicates.cpp src/bsgen/examples/cgal_mesher.cpp
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()

# The CLI: thin; <build>/bsgen.
# The subcommands (apps/bsgen/cmd_*.cpp) form a small library so fuzz targets and tests can drive the real option
# parsing; main.cpp only dispatches.
file(GLOB BSGEN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/bsgen/*.cpp)
list(REMOVE_ITEM BSGEN_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/apps/bsgen/main.cpp)
add_library(bsgen_cli STATIC ${BSGEN_CLI_SOURCES})
target_include_directories(bsgen_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/apps/bsgen)
target_link_libraries(bsgen_cli PUBLIC bsgen_lib spdlog::spdlog CLI11::CLI11)
if(BSGEN_UNITY)
  set_target_properties(bsgen_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 16)
endif()
add_executable(bsgen apps/bsgen/main.cpp)
target_link_libraries(bsgen PRIVATE bsgen_cli)
set_target_properties(bsgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# MPI's link flags carry their own run path, which CMake cannot rewrite at install time: the binary is linked as it
# is installed.
set_target_properties(bsgen PROPERTIES BUILD_WITH_INSTALL_RPATH ON)
install(TARGETS bsgen RUNTIME DESTINATION bin)

if(BSGEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BSGEN_WITH_PYTHON)
  add_subdirectory(python)
endif()
if(BSGEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
