# Python tests of the `trigrasp` module (pytest from Debian's python3-pytest), one CTest test.
if(TARGET trigrasp_python)
  add_test(NAME python_pytest
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_pytest PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;TRIGRASP_BIN=$<TARGET_FILE:trigrasp>;TRIGRASP_SOURCE_DIR=${TRIGRASP_SOURCE_ROOT}")
  # scripts/test --sanitize: an ASan-built module loaded into /usr/bin/python3 needs the
  # ASan runtime first, and libstdc++ preloaded with it (else ASan's __cxa_throw interceptor
  # aborts on the first C++ exception). Leak checking is off for this one test: CPython does not
  # free its own allocations at exit, so LSan would report the interpreter, not trigrasp.
  if(TRIGRASP_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                    OUTPUT_VARIABLE stdcxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    set_property(TEST python_pytest APPEND PROPERTY ENVIRONMENT
      "LD_PRELOAD=${asan_runtime} ${stdcxx_runtime}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
endif()
