# polylub LAMMPS plugin: pair_style polylub and polylub/omp in polylubplugin.so.
#
# Against the PyPI lammps wheel in a Python environment (what `make lammps` does):
#   cmake -S lammps -B lammps/build -DPython3_EXECUTABLE=.venv/bin/python
#   cmake --build lammps/build
# Against any other LAMMPS built with the PLUGIN package:
#   cmake -S lammps -B build-plugin -DLAMMPS_HEADER_DIR=/path/to/lammps/src \
#         [-DMPI_HEADER_DIR=/dir/with/the/mpi.h/LAMMPS/was/built/with]
# See docs/lammps_plugin.md.
cmake_minimum_required(VERSION 3.18)
project(polylub_lammps_plugin LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(POLYLUB_NATIVE "Compile with -march=native (tune for this machine)" ON)
option(POLYLUB_OPENMP "Thread pair_style polylub/omp with OpenMP" ON)
set(LAMMPS_HEADER_DIR "" CACHE PATH
    "Directory with LAMMPS's pair.h (a LAMMPS src/ tree or an installed include/lammps); empty: the PyPI wheel")
set(MPI_HEADER_DIR "" CACHE PATH
    "Directory with the mpi.h that LAMMPS was built with (src/STUBS for a serial LAMMPS); empty: detect")
set(POLYLUB_EXTRA_FORMS_HEADER "" CACHE FILEPATH
    "A header with lubrication forms beyond include/polylub/forms.hpp (their kernels and POLYLUB_EXTRA_FORMS), \
included first in every source (the tests' form: tests/cpp/doubled_form.hpp)")
set(LAMMPS_SMALLBIG_DEFINE "LAMMPS_SMALLBIG" CACHE STRING
    "Integer size setting LAMMPS was built with (LAMMPS_SMALLBIG, LAMMPS_BIGBIG or LAMMPS_SMALLSMALL)")

set(POLYLUB_CORE_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/../include)
if(NOT EXISTS ${POLYLUB_CORE_INCLUDE}/polylub/kernels/simplified.hpp)
  message(FATAL_ERROR "polylub core headers not found in ${POLYLUB_CORE_INCLUDE}")
endif()

set(_from_wheel OFF)
set(_wheel_dir "")
if(NOT LAMMPS_HEADER_DIR)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c "import lammps, os; print(os.path.dirname(lammps.__file__))"
    OUTPUT_VARIABLE _wheel_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc ERROR_QUIET)
  if(NOT _rc EQUAL 0 OR NOT EXISTS ${_wheel_dir}/include/lammps/pair.h)
    message(FATAL_ERROR
      "No LAMMPS headers: ${Python3_EXECUTABLE} cannot import the lammps wheel (pip install 'lammps[mpi]'), "
      "and LAMMPS_HEADER_DIR is not set")
  endif()
  set(LAMMPS_HEADER_DIR ${_wheel_dir}/include/lammps)
  set(_from_wheel ON)
endif()
if(NOT EXISTS ${LAMMPS_HEADER_DIR}/pair.h)
  message(FATAL_ERROR "LAMMPS_HEADER_DIR=${LAMMPS_HEADER_DIR} has no pair.h")
endif()

if(NOT MPI_HEADER_DIR)
  if(_from_wheel)
    # the wheel is built against MPICH (the mpich wheel's libmpi.so.12): its
    # mpi.h sits in the environment's include/
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(sys.prefix)"
                    OUTPUT_VARIABLE _prefix OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(EXISTS ${_prefix}/include/mpi.h)
      set(MPI_HEADER_DIR ${_prefix}/include)
    else()
      message(FATAL_ERROR "The lammps wheel needs the MPICH mpi.h of the mpich wheel in ${_prefix}/include "
                          "(pip install 'lammps[mpi]'), or set MPI_HEADER_DIR")
    endif()
  else()
    # the MPI found here must be the one LAMMPS was built with; a serial
    # LAMMPS uses its STUBS/mpi.h (pass -DMPI_HEADER_DIR=<src>/STUBS)
    find_package(MPI COMPONENTS CXX)
    if(MPI_CXX_FOUND)
      set(MPI_HEADER_DIR ${MPI_CXX_INCLUDE_DIRS})
    elseif(EXISTS ${LAMMPS_HEADER_DIR}/STUBS/mpi.h)
      set(MPI_HEADER_DIR ${LAMMPS_HEADER_DIR}/STUBS)
    else()
      message(FATAL_ERROR "No mpi.h: set MPI_HEADER_DIR to the directory of the mpi.h LAMMPS was built with")
    endif()
  endif()
endif()
message(STATUS "polylub plugin: LAMMPS headers ${LAMMPS_HEADER_DIR}; mpi.h from ${MPI_HEADER_DIR}")

add_library(polylubplugin MODULE src/polylub_plugin.cpp src/pair_polylub.cpp src/pair_polylub_setup.cpp)
set_target_properties(polylubplugin PROPERTIES PREFIX "" SUFFIX ".so"
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# MPI's header first, so that no other MPI's mpi.h on the system is picked up
target_include_directories(polylubplugin BEFORE PRIVATE ${MPI_HEADER_DIR})
target_include_directories(polylubplugin PRIVATE ${LAMMPS_HEADER_DIR} ${POLYLUB_CORE_INCLUDE} src)
target_compile_definitions(polylubplugin PRIVATE ${LAMMPS_SMALLBIG_DEFINE})
target_compile_options(polylubplugin PRIVATE -fno-math-errno -Wall)  # -O3: CMAKE_BUILD_TYPE Release
if(POLYLUB_NATIVE)
  target_compile_options(polylubplugin PRIVATE -march=native)
endif()
if(POLYLUB_EXTRA_FORMS_HEADER)
  if(NOT EXISTS ${POLYLUB_EXTRA_FORMS_HEADER})
    message(FATAL_ERROR "POLYLUB_EXTRA_FORMS_HEADER=${POLYLUB_EXTRA_FORMS_HEADER} does not exist")
  endif()
  target_compile_options(polylubplugin PRIVATE -include ${POLYLUB_EXTRA_FORMS_HEADER})
endif()

if(POLYLUB_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
  if(OpenMP_CXX_FOUND)
    target_compile_options(polylubplugin PRIVATE ${OpenMP_CXX_FLAGS})
    # Share LAMMPS's OpenMP runtime: the wheel bundles its own libgomp, and a
    # second runtime in the process would run a second thread pool.
    set(_gomp "")
    if(_from_wheel)
      file(GLOB _gomp ${_wheel_dir}/../lammps.libs/libgomp*.so*)
    endif()
    if(_gomp)
      list(GET _gomp 0 _gomp)
      message(STATUS "polylub plugin: OpenMP runtime of the wheel ${_gomp}")
      target_link_libraries(polylubplugin PRIVATE ${_gomp})
    else()
      target_link_libraries(polylubplugin PRIVATE OpenMP::OpenMP_CXX)
    endif()
  else()
    message(WARNING "OpenMP not found: polylub/omp will run on one thread")
  endif()
endif()
# symbols of LAMMPS and MPI are resolved from the process that loads the plugin
