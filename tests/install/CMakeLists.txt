# `cmake --install` into a fresh prefix, then another project, the CLI and the Python module use
# the installed package (install_test.sh). It reuses this build's libraries: nothing of trigrasp
# is compiled again.
set(install_test_flags "")
set(install_test_preload "")
if(TRIGRASP_SANITIZE)
  set(install_test_flags "-fsanitize=address,undefined")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE stdcxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(install_test_preload "${asan_runtime} ${stdcxx_runtime}")
endif()
set(install_test_python_dir "")
if(TARGET trigrasp_python)
  set(install_test_python_dir ${TRIGRASP_PYTHON_INSTALL_DIR})
endif()
add_test(NAME install_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${TRIGRASP_SOURCE_ROOT}
          ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER} ${CMAKE_C_COMPILER} "${install_test_flags}"
          /usr/bin/python3 "${install_test_python_dir}" "${install_test_preload}")
set_tests_properties(install_package PROPERTIES TIMEOUT 300
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
