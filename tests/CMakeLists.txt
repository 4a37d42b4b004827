# Unit tests of the pure pair physics (GoogleTest) and integration tests
# through the Python module (pytest), all run by ctest.
find_package(GTest REQUIRED)
file(GLOB UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(lubcontact_unit_tests ${UNIT_TEST_SOURCES})
target_include_directories(lubcontact_unit_tests PRIVATE ${LUBCONTACT_SRC_DIR})
# the library's instruction set, so that the batches are as wide as the pair loop's
target_compile_options(lubcontact_unit_tests PRIVATE ${LUBCONTACT_ARCH_FLAGS} -fno-math-errno)
target_link_libraries(lubcontact_unit_tests PRIVATE GTest::gtest_main)
# the timestep estimate of one type pair, for the pytest tests to hold the printed one to
add_executable(lubcontact_stable_timestep ${CMAKE_CURRENT_SOURCE_DIR}/tools/stable_timestep.cpp)
target_include_directories(lubcontact_stable_timestep PRIVATE ${LUBCONTACT_SRC_DIR})
target_compile_options(lubcontact_stable_timestep PRIVATE ${LUBCONTACT_ARCH_FLAGS})
include(GoogleTest)
gtest_discover_tests(lubcontact_unit_tests TEST_PREFIX "unit." DISCOVERY_TIMEOUT 60)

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
set_tests_properties(pytest.serial PROPERTIES ENVIRONMENT "${_pyenv}" TIMEOUT 2400)
add_test(NAME pytest.mpi2
         COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${LUBCONTACT_PYTHON} -m pytest -q
                 -m mpi -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(pytest.mpi2 PROPERTIES ENVIRONMENT "${_pyenv}" TIMEOUT 2400)
# runs on 1, 2 and 4 ranks, each a child mpirun started by a serial pytest
add_test(NAME pytest.ranks
         COMMAND ${LUBCONTACT_PYTHON} -m pytest -q -m ranks -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(pytest.ranks PROPERTIES ENVIRONMENT "${_pyenv}" TIMEOUT 2400)

find_program(SPHINX_BUILD sphinx-build)
if(SPHINX_BUILD)
  add_test(NAME docs.html
           COMMAND ${SPHINX_BUILD} -W --keep-going -q -b html ${CMAKE_SOURCE_DIR}/docs
                   ${CMAKE_BINARY_DIR}/docs-html)
endif()

# The C++ sources follow LAMMPS's layout (.clang-format at the top): clang-format
# --dry-run -Werror fails on the first file it would change.  Reformat with the
# command in .clang-format; LUBCONTACT_FORMAT_CHECK off lists the entry as
# "Not Run (Disabled)".
option(LUBCONTACT_FORMAT_CHECK "Run the clang-format check of src/ and tests/unit/ in ctest" ON)
find_program(CLANG_FORMAT NAMES clang-format-14 clang-format)
if(CLANG_FORMAT)
  file(GLOB FORMAT_CHECKED_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_SOURCE_DIR}/src/*/*.h ${CMAKE_SOURCE_DIR}/src/*/*.cpp
       ${CMAKE_SOURCE_DIR}/tests/unit/*.h ${CMAKE_SOURCE_DIR}/tests/unit/*.cpp
       ${CMAKE_SOURCE_DIR}/tests/tools/*.cpp)
  add_test(NAME format.clang-format
           COMMAND ${CLANG_FORMAT} --dry-run -Werror -style=file ${FORMAT_CHECKED_SOURCES}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  if(NOT LUBCONTACT_FORMAT_CHECK)
    set_tests_properties(format.clang-format PROPERTIES DISABLED TRUE)
  endif()
endif()
