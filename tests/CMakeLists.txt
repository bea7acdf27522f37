find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB BSGEN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(bsgen_tests ${BSGEN_TEST_SOURCES} test_support.cpp)
target_link_libraries(bsgen_tests PRIVATE bsgen_lib GTest::gtest GTest::gtest_main)
target_include_directories(bsgen_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(bsgen_tests PRIVATE BSGEN_DEFAULT_MESH_DIR="${BSGEN_MESH_DIR}"
                                               BSGEN_CLI_PATH="$<TARGET_FILE:bsgen>")
add_dependencies(bsgen_tests bsgen)
gtest_discover_tests(bsgen_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
