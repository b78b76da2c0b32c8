# Python tests of the `trigrasp` module (pytest from Debian's python3-pytest), one CTest test.
if(TARGET trigrasp_python)
  add_test(NAME python_pytest
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_pytest PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;TRIGRASP_BIN=$<TARGET_FILE:trigrasp>;TRIGRASP_SOURCE_DIR=${TRIGRASP_SOURCE_ROOT}")
endif()
