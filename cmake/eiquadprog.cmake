# eiquadprog (the safety filter's QP solver, docs/safety-filter.md) comes from PyPI as a build
# requirement (pyproject.toml), which installs its headers and CMake package under
# site-packages/cmeel.prefix. Only the header-only real-time solver is used, so the control
# library takes the include directory alone, privately: nothing is linked and the installed
# package asks its consumers for nothing more. Searched for: an eiquadprog already on
# CMAKE_PREFIX_PATH, then the cmeel prefix of the Python running the build (scikit-build-core) or
# of this checkout's .venv (a plain CMake build, as for the C++ tests).
set(pigeon_eiquadprog_hints)
foreach(python ${Python_EXECUTABLE} ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/.venv/bin/python)
  if(EXISTS ${python})
    execute_process(
      COMMAND ${python} -c "import sysconfig; print(sysconfig.get_paths()['purelib'])"
      OUTPUT_VARIABLE site_packages OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(site_packages)
      list(APPEND pigeon_eiquadprog_hints ${site_packages}/cmeel.prefix)
    endif()
  endif()
endforeach()
find_path(PIGEON_EIQUADPROG_INCLUDE_DIR eiquadprog/eiquadprog-rt.hpp
  HINTS ${pigeon_eiquadprog_hints} PATH_SUFFIXES include)
if(NOT PIGEON_EIQUADPROG_INCLUDE_DIR)
  message(FATAL_ERROR "eiquadprog not found: install it from PyPI into the build's Python "
                      "(tools/setup.sh does: pip install eiquadprog), or put its prefix on CMAKE_PREFIX_PATH")
endif()
message(STATUS "eiquadprog headers: ${PIGEON_EIQUADPROG_INCLUDE_DIR}")
