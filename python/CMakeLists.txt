# The Python module `bsgen` (docs/python.md): the compiled part bsgen._bsgen (src/, pybind11) and the package
# python/bsgen/. Both land in <build>/python/bsgen, so `PYTHONPATH=<build>/python python3 -c "import bsgen"` works from
# the build tree; `cmake --install` puts the package into Debian python3's site-packages (BSGEN_PYTHON_DIR).

file(GLOB BSGEN_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(bsgen_python MODULE NO_EXTRAS ${BSGEN_PY_SOURCES})
target_link_libraries(bsgen_python PRIVATE bsgen_cli)
set(BSGEN_PY_PACKAGE ${CMAKE_BINARY_DIR}/python/bsgen)
set_target_properties(bsgen_python PROPERTIES OUTPUT_NAME _bsgen LIBRARY_OUTPUT_DIRECTORY ${BSGEN_PY_PACKAGE})
if(BSGEN_UNITY)
  # pybind11's headers are most of each file's compile time: one translation unit (CI: 35 s of CPU instead of 70).
  set_target_properties(bsgen_python PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
endif()

# The pure-Python part, copied beside the extension on every build.
file(GLOB BSGEN_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bsgen/*.py)
set(BSGEN_PY_COPIES)
foreach(f ${BSGEN_PY_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${BSGEN_PY_PACKAGE}/${name} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f}
                             ${BSGEN_PY_PACKAGE}/${name} DEPENDS ${f} VERBATIM)
  list(APPEND BSGEN_PY_COPIES ${BSGEN_PY_PACKAGE}/${name})
endforeach()
add_custom_target(bsgen_python_files ALL DEPENDS ${BSGEN_PY_COPIES})
add_dependencies(bsgen_python bsgen_python_files)

# Under the install prefix, where Debian's python3 looks for local packages: with the default prefix /usr/local,
# /usr/local/lib/python3.11/dist-packages (Python3_SITEARCH is Debian's own /usr/lib/python3/dist-packages, dpkg's).
set(BSGEN_PYTHON_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages" CACHE PATH
    "Where cmake --install puts the Python package bsgen (relative: under CMAKE_INSTALL_PREFIX)")
install(TARGETS bsgen_python LIBRARY DESTINATION ${BSGEN_PYTHON_DIR}/bsgen)
install(FILES ${BSGEN_PY_FILES} DESTINATION ${BSGEN_PYTHON_DIR}/bsgen)

if(BSGEN_BUILD_TESTS)
  # pytest (python3-pytest) on python/tests with the package of this build tree.
  add_test(NAME python_module COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                      ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  # COST: a fresh build tree has no test timings, and started last this 20 s suite would run alone at the end.
  set_tests_properties(python_module PROPERTIES TIMEOUT 600 COST 60 ENVIRONMENT
                       "PYTHONPATH=${CMAKE_BINARY_DIR}/python;BSGEN_CLI=$<TARGET_FILE:bsgen>;BSGEN_BUILD_DIR=${CMAKE_BINARY_DIR};OMP_NUM_THREADS=2")
endif()
