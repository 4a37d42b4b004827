# Unit tests of the pure pair physics (GoogleTest) and integration tests
# through the Python module (pytest), all run by ctest.
find_package(GTest REQUIRED)
file(GLOB UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
file(GLOB AVX2_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_avx2.cpp)
file(GLOB AVX512_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_avx512.cpp)
list(REMOVE_ITEM UNIT_TEST_SOURCES ${AVX2_UNIT_TEST_SOURCES} ${AVX512_UNIT_TEST_SOURCES})
add_executable(lubcontact_unit_tests ${UNIT_TEST_SOURCES})
target_include_directories(lubcontact_unit_tests PRIVATE ${LUBCONTACT_SRC_DIR})
target_link_libraries(lubcontact_unit_tests PRIVATE GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(lubcontact_unit_tests TEST_PREFIX "unit." DISCOVERY_TIMEOUT 60)

# The AVX2 3-vectors and lanes (unit/*_avx2.cpp), in an executable of their
# own built for AVX2 (nothing else in it may run on a CPU without), where
# this machine can run it.
if(LUBCONTACT_HAVE_AVX2)
  include(CheckCXXSourceRuns)
  check_cxx_source_runs("int main() { return (__builtin_cpu_supports(\"avx2\") &&
                         __builtin_cpu_supports(\"fma\")) ? 0 : 1; }" LUBCONTACT_CPU_RUNS_AVX2)
  if(LUBCONTACT_CPU_RUNS_AVX2)
    add_executable(lubcontact_unit_tests_avx2 ${AVX2_UNIT_TEST_SOURCES})
    target_compile_options(lubcontact_unit_tests_avx2 PRIVATE -mavx2 -mfma)
    target_include_directories(lubcontact_unit_tests_avx2 PRIVATE ${LUBCONTACT_SRC_DIR})
    target_link_libraries(lubcontact_unit_tests_avx2 PRIVATE GTest::gtest_main)
    gtest_discover_tests(lubcontact_unit_tests_avx2 TEST_PREFIX "unit." DISCOVERY_TIMEOUT 60)
  endif()
  # the same for the AVX-512 lanes (unit/*_avx512.cpp)
  check_cxx_source_runs("int main() { return (__builtin_cpu_supports(\"avx512f\") &&
                         __builtin_cpu_supports(\"avx512dq\")) ? 0 : 1; }" LUBCONTACT_CPU_RUNS_AVX512)
  if(LUBCONTACT_CPU_RUNS_AVX2 AND LUBCONTACT_CPU_RUNS_AVX512)
    add_executable(lubcontact_unit_tests_avx512 ${AVX512_UNIT_TEST_SOURCES})
    target_compile_options(lubcontact_unit_tests_avx512 PRIVATE -mavx2 -mfma -mavx512f -mavx512dq
                           -Wno-maybe-uninitialized)
    target_include_directories(lubcontact_unit_tests_avx512 PRIVATE ${LUBCONTACT_SRC_DIR})
    target_link_libraries(lubcontact_unit_tests_avx512 PRIVATE GTest::gtest_main)
    gtest_discover_tests(lubcontact_unit_tests_avx512 TEST_PREFIX "unit." DISCOVERY_TIMEOUT 60)
  endif()
  # the AVX2 and AVX-512 loops' objects may define, besides their loops, only
  # functions of the kernels' avx2/avx512 namespaces: any other inline function
  # compiled there could be the copy the linker keeps for the generic code too
  add_test(NAME build.avx2_object_symbols
           COMMAND sh ${CMAKE_SOURCE_DIR}/tools/check-avx2-symbols "$<TARGET_OBJECTS:lubcontact>")
endif()

# Debian's python3 with python3-lammps, numpy and pytest (not the first python3 on PATH).
set(LUBCONTACT_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with python3-lammps, numpy, pytest")
# The 'lammps' module of the LAMMPS built against (LAMMPS_PYTHON_DIR) comes
# first when set; otherwise Debian's python3-lammps is used.
set(_pythonpath "${CMAKE_SOURCE_DIR}/python")
if(LAMMPS_PYTHON_DIR)
  set(_pythonpath "${CMAKE_SOURCE_DIR}/python:${LAMMPS_PYTHON_DIR}")
endif()
set(_pyenv "LUBCONTACT_BUILD_DIR=${CMAKE_BINARY_DIR}" "PYTHONPATH=${_pythonpath}"
           "OMPI_MCA_rmaps_base_oversubscribe=1" "OMPI_ALLOW_RUN_AS_ROOT=1"
           "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
add_test(NAME pytest.serial
         COMMAND ${LUBCONTACT_PYTHON} -m pytest -q -m "not mpi and not ranks" -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(pytest.serial PROPERTIES ENVIRONMENT "${_pyenv}" TIMEOUT 1200)
add_test(NAME pytest.mpi2
         COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${LUBCONTACT_PYTHON} -m pytest -q
                 -m mpi -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(pytest.mpi2 PROPERTIES ENVIRONMENT "${_pyenv}" TIMEOUT 1200)
# runs on 1, 2 and 4 ranks, each a child mpirun started by a serial pytest
add_test(NAME pytest.ranks
         COMMAND ${LUBCONTACT_PYTHON} -m pytest -q -m ranks -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(pytest.ranks PROPERTIES ENVIRONMENT "${_pyenv}" TIMEOUT 1200)

find_program(SPHINX_BUILD sphinx-build)
if(SPHINX_BUILD)
  add_test(NAME docs.html
           COMMAND ${SPHINX_BUILD} -W --keep-going -q -b html ${CMAKE_SOURCE_DIR}/docs
                   ${CMAKE_BINARY_DIR}/docs-html)
endif()
