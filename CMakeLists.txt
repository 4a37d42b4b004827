# LubContact: a LAMMPS package for the rheology of dense non-Brownian suspensions.
#
# Builds liblubcontact.so (all styles, lubcontact_register() and the
# lammpsplugin_init() entry), the launcher lmp_lubcontact, and the tests.
#
#   cmake -S . -B build [-D LAMMPS_SOURCE_DIR=<lammps>/src] [-D LAMMPS_LIBRARY=<liblammps.so>]
#
# By default it uses Debian's liblammps and the matching source headers that
# tools/fetch-lammps-source unpacks into ~/.cache/lubcontact.
cmake_minimum_required(VERSION 3.16)
project(LubContact VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 11 CACHE STRING "C++ standard (LAMMPS 29Sep2021 uses C++11)")
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FindLAMMPSForLubContact)

find_package(MPI REQUIRED COMPONENTS CXX)

set(LUBCONTACT_SRC_DIR ${CMAKE_CURRENT_SOURCE_DIR}/src/USER-LUBCONTACT)
file(GLOB LUBCONTACT_SOURCES CONFIGURE_DEPENDS ${LUBCONTACT_SRC_DIR}/*.cpp)
# The pair loop is also built for AVX2 + FMA and its lane form for AVX-512, on
# x86-64; the pair style runs the best the CPU has (pair_style lubcontact keyword kernel).
set(LUBCONTACT_AVX2_SOURCE ${LUBCONTACT_SRC_DIR}/pair_lubcontact_avx2.cpp)
set(LUBCONTACT_AVX512_SOURCE ${LUBCONTACT_SRC_DIR}/pair_lubcontact_avx512.cpp)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(LUBCONTACT_HAVE_AVX2 ON)
  set_source_files_properties(${LUBCONTACT_AVX2_SOURCE} PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  # (GCC 12 warns about the undefined upper lanes inside its own AVX-512 intrinsics)
  set_source_files_properties(${LUBCONTACT_AVX512_SOURCE} PROPERTIES
                              COMPILE_OPTIONS "-mavx2;-mfma;-mavx512f;-mavx512dq;-Wno-maybe-uninitialized")
else()
  set(LUBCONTACT_HAVE_AVX2 OFF)
  list(REMOVE_ITEM LUBCONTACT_SOURCES ${LUBCONTACT_AVX2_SOURCE} ${LUBCONTACT_AVX512_SOURCE})
endif()

add_library(lubcontact SHARED ${LUBCONTACT_SOURCES})
target_include_directories(lubcontact PUBLIC ${LUBCONTACT_SRC_DIR})
target_include_directories(lubcontact SYSTEM PUBLIC ${LAMMPS_SOURCE_DIR})
target_compile_definitions(lubcontact PUBLIC ${LAMMPS_SIZE_DEFINE}
                           LUBCONTACT_LAMMPS_VERSION=${LAMMPS_VERSION_NUMBER})
target_link_libraries(lubcontact PUBLIC ${LAMMPS_LIBRARY} MPI::MPI_CXX)
target_compile_options(lubcontact PRIVATE -Wall -Wextra -Wno-unused-parameter)
# a square root or logarithm of the pair loop never needs to set errno
target_compile_options(lubcontact PRIVATE -fno-math-errno)
if(LUBCONTACT_HAVE_AVX2)
  target_compile_definitions(lubcontact PRIVATE LUBCONTACT_HAVE_AVX2)
endif()
# no MPI C++ bindings (as LAMMPS builds): their inline functions would
# otherwise also be compiled, for AVX2, into the AVX2 loop's object
target_compile_definitions(lubcontact PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
target_link_libraries(lubcontact PRIVATE Eigen3::Eigen)

add_executable(lmp_lubcontact src/launcher/main.cpp)
target_link_libraries(lmp_lubcontact PRIVATE lubcontact)

# The Python module finds the library through this file next to it.
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/lubcontact-paths.txt
     CONTENT "library=$<TARGET_FILE:lubcontact>\nlauncher=$<TARGET_FILE:lmp_lubcontact>\n\
lammps_version=${LAMMPS_VERSION_NUMBER}\nlmp=${LAMMPS_EXECUTABLE}\n")

install(TARGETS lubcontact lmp_lubcontact)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
