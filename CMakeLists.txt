cmake_minimum_required(VERSION 3.22)
project(cablesim VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
add_compile_options(-Wall -Wextra)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# the vector instructions of the machine that builds (AVX2 and FMA, AVX-512
# where the CPU has it), which Eigen's kernels use: with AVX-512 the NMPC step
# is about 25 to 30 % shorter than the portable build's, and the QP's
# iterations 10 to 30 % shorter than with AVX2 alone (docs/speed.md). the
# binaries then need a CPU with the same instructions, and results differ from
# a build without in the last digits. OFF: the portable x86-64 baseline.
# gcc 12's false positives with AVX-512 are silenced for Eigen's text only, by
# a header included before every C++ source (cmake/eigen_avx512_gcc12.h)
option(CABLESIM_NATIVE "compile for the CPU of the building machine (-march=native)" ON)
if(CABLESIM_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native CABLESIM_HAS_MARCH_NATIVE)
  if(CABLESIM_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      include_directories(SYSTEM ${EIGEN3_INCLUDE_DIRS})
      add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:--include=${CMAKE_SOURCE_DIR}/cmake/eigen_avx512_gcc12.h>")
    endif()
  endif()
endif()

find_package(yaml-cpp REQUIRED)
find_package(NLopt REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# the QP's Riccati products by machine code generated for their sizes
# (libxsmm, Debian's libxsmm-dev): about twice as fast as Eigen's kernels at
# the NMPC's sizes. native builds only: the code is generated for the CPU
# that runs it, so results follow that CPU (the portable build keeps Eigen's
# products). its BLAS fallback is the library's own stub (xsmmnoblas, linked
# after it)
option(CABLESIM_XSMM "generated kernels for the QP's products in a native build (libxsmm)" ON)
add_library(cablesim_xsmm INTERFACE)
if(CABLESIM_XSMM AND CABLESIM_NATIVE AND CABLESIM_HAS_MARCH_NATIVE)
  find_path(XSMM_INCLUDE_DIR libxsmm.h REQUIRED)
  find_library(XSMM_LIBRARY NAMES xsmm REQUIRED)
  find_library(XSMM_NOBLAS_LIBRARY NAMES xsmmnoblas REQUIRED)
  find_package(Threads REQUIRED)
  target_include_directories(cablesim_xsmm SYSTEM INTERFACE ${XSMM_INCLUDE_DIR})
  target_link_libraries(cablesim_xsmm INTERFACE ${XSMM_LIBRARY} ${XSMM_NOBLAS_LIBRARY} Threads::Threads
                        ${CMAKE_DL_LIBS} rt m)
  target_compile_definitions(cablesim_xsmm INTERFACE CABLESIM_HAVE_XSMM)
endif()

# the Debian mujoco config names a qhull include folder that is not installed:
# import the library directly.
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
add_library(cablesim_mujoco INTERFACE)
target_link_libraries(cablesim_mujoco INTERFACE ${MUJOCO_LIBRARY})
target_include_directories(cablesim_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})

# every library includes headers as "folder/header.h" from the top level.
set(CABLESIM_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
set(CABLESIM_PYTHON /usr/bin/python3 CACHE FILEPATH "python with matplotlib for plots")

# the Python package (python/), on by default when pybind11 is found; for
# the Python of CABLESIM_PYTHON (Debian's, with its python3-dev)
if(NOT PYTHON_EXECUTABLE)
  set(PYTHON_EXECUTABLE ${CABLESIM_PYTHON} CACHE FILEPATH "the Python the module is built for")
endif()
find_package(pybind11 CONFIG QUIET)
option(CABLESIM_PYTHON_MODULE "build the cablesim Python package (pybind11)" ${pybind11_FOUND})
if(CABLESIM_PYTHON_MODULE AND NOT pybind11_FOUND)
  message(FATAL_ERROR "CABLESIM_PYTHON_MODULE needs pybind11 (Debian: pybind11-dev python3-dev)")
endif()

enable_testing()
set(cablesim_dirs common platform scenarios models controller bridge disturbances sim render campaign)
if(CABLESIM_PYTHON_MODULE)
  list(APPEND cablesim_dirs pyctl)
endif()
list(APPEND cablesim_dirs app bench)
if(CABLESIM_PYTHON_MODULE)
  list(APPEND cablesim_dirs python)
endif()
foreach(dir ${cablesim_dirs} tests)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(CABLESIM_PYTHON_MODULE)
  # the libraries the module links: position-independent code, with calls
  # inside a library bound as in a program (no interposition)
  foreach(lib cablesim_common cablesim_platform cablesim_scenarios cablesim_models cablesim_controller cablesim_qp
          cablesim_nmpc cablesim_bridge cablesim_disturbances cablesim_sim)
    set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
  endforeach()
endif()
