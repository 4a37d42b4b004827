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
# The instruction set, chosen here as LAMMPS's accelerator packages choose
# theirs: the pair style's SIMD loop works on as many pairs at once as the
# compiler's vectors hold (8 with AVX-512, 4 with AVX, 2 with SSE2 or NEON).
# native: this machine's (the build then runs on CPUs like it); any other
# value is passed as -march=VALUE; "default" leaves the compiler's own.
set(LUBCONTACT_ARCH native CACHE STRING "-march for the package: native, default, or an -march value")
if(LUBCONTACT_ARCH STREQUAL "default")
  set(LUBCONTACT_ARCH_FLAGS "")
else()
  set(LUBCONTACT_ARCH_FLAGS "-march=${LUBCONTACT_ARCH}")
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
target_compile_options(lubcontact PRIVATE ${LUBCONTACT_ARCH_FLAGS})
# no MPI C++ bindings, as LAMMPS builds
target_compile_definitions(lubcontact PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
# lubcontact_register.cpp (lubcontact_register(), lammpsplugin_init()) is
# compiled only here; dropped into a LAMMPS source tree it compiles to nothing
target_compile_definitions(lubcontact PRIVATE LUBCONTACT_LIBRARY_BUILD)

add_executable(lmp_lubcontact src/launcher/main.cpp)
target_link_libraries(lmp_lubcontact PRIVATE lubcontact)

# The Python module finds the library through this file next to it.
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/lubcontact-paths.txt
     CONTENT "library=$<TARGET_FILE:lubcontact>\nlauncher=$<TARGET_FILE:lmp_lubcontact>\n\
lammps_version=${LAMMPS_VERSION_NUMBER}\nlmp=${LAMMPS_EXECUTABLE}\narch=${LUBCONTACT_ARCH}\n")

install(TARGETS lubcontact lmp_lubcontact)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
