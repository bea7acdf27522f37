find_package(benchmark REQUIRED)
file(GLOB BSGEN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_executable(bsgen_bench ${BSGEN_BENCH_SOURCES})
target_link_libraries(bsgen_bench PRIVATE bsgen_lib benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(bsgen_bench PRIVATE BSGEN_DEFAULT_MESH_DIR="${BSGEN_MESH_DIR}")
set_target_properties(bsgen_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
set_target_properties(bsgen_bench PROPERTIES EXCLUDE_FROM_ALL TRUE) # built on request (--target bsgen_bench), not by the README/CI build
