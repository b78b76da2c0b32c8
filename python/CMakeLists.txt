# The Python module `trigrasp` (pybind11 + numpy), contract §8. Built into ${CMAKE_BINARY_DIR}/python
# as trigrasp.cpython-*.so: `PYTHONPATH=<build>/python python3 -c "import trigrasp"`.
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "trigrasp Python module skipped: Python3 development files or pybind11 missing")
  return()
endif()

# NO_EXTRAS: no LTO (it would re-optimise every static library at link time, slowly).
pybind11_add_module(trigrasp_python MODULE NO_EXTRAS trigrasp_module.cc dataset_bindings.cc)
set_target_properties(trigrasp_python PROPERTIES
  OUTPUT_NAME trigrasp
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_include_directories(trigrasp_python PRIVATE ${TRIGRASP_SOURCE_ROOT})
target_link_libraries(trigrasp_python PRIVATE trigrasp::dataset trigrasp::json trigrasp::planning)

# Installed into a site-packages style folder under the prefix: with the default
# (lib/pythonX.Y/dist-packages) Debian's python3 finds it under /usr/local without PYTHONPATH.
set(TRIGRASP_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where `cmake --install` puts the Python module (relative to the prefix)")
install(TARGETS trigrasp_python LIBRARY DESTINATION ${TRIGRASP_PYTHON_INSTALL_DIR})
