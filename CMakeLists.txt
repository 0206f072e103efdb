# Cross_field_quad_meshing: a header-only CGAL-style package plus the `cfqm` command-line program.
cmake_minimum_required(VERSION 3.12...3.25)
project(Cross_field_quad_meshing LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# CGAL 5.5.1 does not set a build type for target-based projects: an empty one means -O0.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(CTest)
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED)
include(CGAL_Eigen3_support)

add_library(Cross_field_quad_meshing INTERFACE)
add_library(CGAL::Cross_field_quad_meshing ALIAS Cross_field_quad_meshing)
target_include_directories(Cross_field_quad_meshing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(Cross_field_quad_meshing INTERFACE CGAL::CGAL CGAL::Eigen3_support)

# Optional faster sparse Cholesky (SuiteSparse CHOLMOD); Eigen's SimplicialLDLT is the fallback.
option(CFQM_USE_CHOLMOD "Use CHOLMOD for sparse factorisations when found" ON)
if(CFQM_USE_CHOLMOD)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(CHOLMOD_LIBRARY cholmod)
  if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
    message(STATUS "CHOLMOD found: ${CHOLMOD_LIBRARY}")
    target_include_directories(Cross_field_quad_meshing INTERFACE ${CHOLMOD_INCLUDE_DIR})
    target_link_libraries(Cross_field_quad_meshing INTERFACE ${CHOLMOD_LIBRARY})
    target_compile_definitions(Cross_field_quad_meshing INTERFACE CGAL_CFQM_USE_CHOLMOD)
    # CHOLMOD 3 opens OpenMP regions of a compiled-in 4 threads in its supernodal factorisation (see
    # sparse_solver.h): with the OpenMP runtime linked (its library only: no -fopenmp, so that our own code and
    # Eigen stay serial), Sparse_spd_solver runs CHOLMOD's regions on one thread.
    find_package(OpenMP COMPONENTS CXX QUIET)
    if(OpenMP_CXX_FOUND AND OpenMP_CXX_LIBRARIES)
      message(STATUS "CHOLMOD's OpenMP regions run serially (OpenMP runtime: ${OpenMP_CXX_LIBRARIES})")
      target_include_directories(Cross_field_quad_meshing INTERFACE ${OpenMP_CXX_INCLUDE_DIRS})
      target_link_libraries(Cross_field_quad_meshing INTERFACE ${OpenMP_CXX_LIBRARIES})
      target_compile_definitions(Cross_field_quad_meshing INTERFACE CGAL_CFQM_SERIAL_CHOLMOD)
    endif()
  else()
    message(STATUS "CHOLMOD not found: using Eigen::SimplicialLDLT")
  endif()
endif()

set(CFQM_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Team data folder (bench domains, quadcheck.py); tests that need it skip when it is absent")

add_subdirectory(cli)
add_subdirectory(examples/Cross_field_quad_meshing)
if(BUILD_TESTING)
  add_subdirectory(test/Cross_field_quad_meshing)
endif()
add_subdirectory(benchmark)
