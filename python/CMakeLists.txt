# The trike Python package (docs/python.md): the C extension trike._trike over libtrike's C
# API, linked with the library's objects, and the package's Python files, laid out in
# build/python/trike so that PYTHONPATH=build/python imports it from the build tree.
set(trike_py_dir ${PROJECT_BINARY_DIR}/python/trike)
Python3_add_library(trike_python MODULE _trike.c $<TARGET_OBJECTS:trike_obj>)
target_include_directories(trike_python PRIVATE ${PROJECT_SOURCE_DIR}/lib/include ${PROJECT_BINARY_DIR}/include)
target_link_libraries(trike_python PRIVATE Python3::NumPy PkgConfig::TRIKE_LAPACKE PkgConfig::TRIKE_OPENBLAS
                      PkgConfig::TRIKE_FYAML PkgConfig::TRIKE_FFTW ${CMAKE_DL_LIBS} Threads::Threads m)
set_target_properties(trike_python PROPERTIES OUTPUT_NAME _trike LIBRARY_OUTPUT_DIRECTORY ${trike_py_dir})
configure_file(trike/__init__.py ${trike_py_dir}/__init__.py COPYONLY)

# cmake --install: into Debian's site directory for the prefix (/usr/local/lib/python3/dist-packages)
set(TRIKE_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING "where the trike package is installed, under the prefix")
install(TARGETS trike_python LIBRARY DESTINATION ${TRIKE_PYTHON_INSTALL_DIR}/trike)
install(FILES trike/__init__.py DESTINATION ${TRIKE_PYTHON_INSTALL_DIR}/trike)

if(TRIKE_BUILD_TESTS)
  add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set(trike_py_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "TRIKE_CLI=$<TARGET_FILE:trike_cli>"
      "TRIKE_SOURCE=${PROJECT_SOURCE_DIR}")
  if(TRIKE_SANITIZE) # the interpreter is not built with the sanitizers: their runtime goes first
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE trike_asan
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE trike_ubsan
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND trike_py_env "LD_PRELOAD=${trike_asan}:${trike_ubsan}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(python PROPERTIES ENVIRONMENT "${trike_py_env}")
endif()
