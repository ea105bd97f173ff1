# Finds trike's Debian-packaged dependencies with pkg-config and, when one is missing, stops
# with the name of the Debian package that provides it.
find_package(PkgConfig QUIET)
if(NOT PKG_CONFIG_FOUND)
  message(FATAL_ERROR "pkg-config not found: install the Debian package 'pkgconf' (apt-get install pkgconf)")
endif()

function(trike_require_pc target module debpkg)
  pkg_check_modules(${target} QUIET IMPORTED_TARGET ${module})
  if(NOT ${target}_FOUND)
    message(FATAL_ERROR "${module} not found: install the Debian package '${debpkg}' (apt-get install ${debpkg})")
  endif()
endfunction()

trike_require_pc(TRIKE_LAPACKE lapacke liblapacke-dev)
trike_require_pc(TRIKE_OPENBLAS openblas libopenblas-dev)
trike_require_pc(TRIKE_FYAML libfyaml libfyaml-dev)
trike_require_pc(TRIKE_FFTW fftw3 libfftw3-dev)
trike_require_pc(TRIKE_PLPLOT plplot libplplot-dev)
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)
if(TRIKE_BUILD_TESTS)
  trike_require_pc(TRIKE_CMOCKA cmocka libcmocka-dev)
endif()
