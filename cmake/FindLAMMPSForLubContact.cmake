# Locate the LAMMPS library and the full source tree whose headers match it,
# and check that the settings the package is compiled with (integer sizes,
# MPI, version) are the ones the library was built with.
#
# Inputs (cache variables):
#   LAMMPS_SOURCE_DIR  LAMMPS's src/ folder (all internal headers)
#   LAMMPS_LIBRARY     the liblammps shared library to link and load into
#   LAMMPS_SIZES       smallbig (LAMMPS default), bigbig or smallsmall
# Outputs: LAMMPS_SIZE_DEFINE, LAMMPS_VERSION_STRING, LAMMPS_VERSION_NUMBER,
#          LAMMPS_EXECUTABLE (may be NOTFOUND), LAMMPS_PYTHON_DIR (may be empty);
#          raises CMAKE_CXX_STANDARD to 17 for headers that want it.

if(DEFINED ENV{XDG_CACHE_HOME})
  set(_lubcontact_cache "$ENV{XDG_CACHE_HOME}/lubcontact")
else()
  set(_lubcontact_cache "$ENV{HOME}/.cache/lubcontact")
endif()
set(LAMMPS_SOURCE_DIR "${_lubcontact_cache}/lammps-29Sep2021/src" CACHE PATH
    "LAMMPS src/ folder whose headers match LAMMPS_LIBRARY")
set(LAMMPS_SIZES "smallbig" CACHE STRING "LAMMPS integer sizes: smallbig, bigbig or smallsmall")
set_property(CACHE LAMMPS_SIZES PROPERTY STRINGS smallbig bigbig smallsmall)

if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/pair.h" OR NOT EXISTS "${LAMMPS_SOURCE_DIR}/fix_neigh_history.h")
  message(FATAL_ERROR
    "LAMMPS source headers not found in LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR}\n"
    "On Debian 12 run tools/fetch-lammps-source (it downloads Debian's source package of the "
    "installed liblammps into ${_lubcontact_cache}); for your own LAMMPS pass "
    "-D LAMMPS_SOURCE_DIR=<lammps>/src -D LAMMPS_LIBRARY=<path>/liblammps.so")
endif()

find_library(LAMMPS_LIBRARY NAMES lammps lammps_mpi
             DOC "LAMMPS shared library the package is loaded into")
if(NOT LAMMPS_LIBRARY)
  message(FATAL_ERROR
    "liblammps not found. On Debian 12: apt-get install liblammps-dev lammps "
    "(or run ./lubcontact setup); for your own LAMMPS pass -D LAMMPS_LIBRARY=<path>/liblammps.so "
    "(a LAMMPS built with -D BUILD_SHARED_LIBS=on)")
endif()

string(TOUPPER "${LAMMPS_SIZES}" _sizes)
if(NOT _sizes MATCHES "^(SMALLBIG|BIGBIG|SMALLSMALL)$")
  message(FATAL_ERROR "LAMMPS_SIZES must be smallbig, bigbig or smallsmall, not '${LAMMPS_SIZES}'")
endif()
set(LAMMPS_SIZE_DEFINE "LAMMPS_${_sizes}")

file(STRINGS "${LAMMPS_SOURCE_DIR}/version.h" _version_line REGEX "define LAMMPS_VERSION ")
string(REGEX REPLACE ".*\"(.*)\".*" "\\1" LAMMPS_VERSION_STRING "${_version_line}")

# Newer LAMMPS headers (e.g. 4Feb2025) stop with #error below C++17.
file(STRINGS "${LAMMPS_SOURCE_DIR}/lmptype.h" _wants_cxx17 REGEX "requiring C\\+\\+17")
if(_wants_cxx17 AND CMAKE_CXX_STANDARD LESS 17)
  message(STATUS "LAMMPS ${LAMMPS_VERSION_STRING} headers want C++17: CMAKE_CXX_STANDARD set to 17")
  set(CMAKE_CXX_STANDARD 17 CACHE STRING "C++ standard (the LAMMPS headers want C++17)" FORCE)
endif()

find_package(MPI REQUIRED COMPONENTS CXX)

# Compile a probe against the headers and run it against the library: the
# sizes the headers give must equal the library's, and both must agree on
# MPI and on the version.
set(_probe_dir "${CMAKE_BINARY_DIR}/lammps-probe")
try_run(_probe_run _probe_compile "${_probe_dir}"
        "${CMAKE_CURRENT_LIST_DIR}/lammps_probe.cpp"
        CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${LAMMPS_SOURCE_DIR}"
        COMPILE_DEFINITIONS -D${LAMMPS_SIZE_DEFINE}
        LINK_LIBRARIES ${LAMMPS_LIBRARY} MPI::MPI_CXX
        CXX_STANDARD ${CMAKE_CXX_STANDARD}
        COMPILE_OUTPUT_VARIABLE _probe_compile_out
        RUN_OUTPUT_VARIABLE _probe_out)
if(NOT _probe_compile)
  message(FATAL_ERROR "Cannot compile a program against LAMMPS headers in ${LAMMPS_SOURCE_DIR} "
                      "and link ${LAMMPS_LIBRARY}:\n${_probe_compile_out}")
endif()
if(NOT _probe_run EQUAL 0)
  message(FATAL_ERROR "LAMMPS headers and library do not match:\n${_probe_out}\n"
    "Use the source tree of the very LAMMPS version of ${LAMMPS_LIBRARY}, "
    "and set -D LAMMPS_SIZES= to the integer sizes it was built with.")
endif()
string(REGEX MATCH "version=([0-9]+)" _m "${_probe_out}")
set(LAMMPS_VERSION_NUMBER "${CMAKE_MATCH_1}")
message(STATUS "LAMMPS ${LAMMPS_VERSION_STRING} (${LAMMPS_VERSION_NUMBER}), ${LAMMPS_SIZES}, MPI: "
               "headers ${LAMMPS_SOURCE_DIR}, library ${LAMMPS_LIBRARY}")

# The lmp executable and Python module of that LAMMPS, for the tests (plugin
# load, Python); optional. By default: bin/lmp and python/ beside the library's lib/.
get_filename_component(_lammps_prefix "${LAMMPS_LIBRARY}" DIRECTORY)
get_filename_component(_lammps_prefix "${_lammps_prefix}" DIRECTORY)
find_program(LAMMPS_EXECUTABLE NAMES lmp lmp_mpi HINTS "${_lammps_prefix}/bin" NO_DEFAULT_PATH
             DOC "lmp of the LAMMPS in LAMMPS_LIBRARY (tests: plugin load)")
if(NOT LAMMPS_EXECUTABLE)
  find_program(LAMMPS_EXECUTABLE NAMES lmp lmp_mpi DOC "lmp of the LAMMPS in LAMMPS_LIBRARY")
endif()
if(EXISTS "${_lammps_prefix}/python/lammps/core.py")
  set(_python_default "${_lammps_prefix}/python")
else()
  set(_python_default "")
endif()
set(LAMMPS_PYTHON_DIR "${_python_default}" CACHE PATH
    "folder holding the 'lammps' Python module of LAMMPS_LIBRARY (empty: the system's)")

