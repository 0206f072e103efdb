cmake_minimum_required(VERSION 3.12...3.25)
project(Cross_field_quad_meshing_Examples)
find_package(CGAL REQUIRED)
if(NOT TARGET CGAL::Cross_field_quad_meshing)   # configured on its own
  find_package(Eigen3 3.3 REQUIRED)
  include(CGAL_Eigen3_support)
  add_library(cfqm_headers INTERFACE)
  target_include_directories(cfqm_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/../../include)
  target_link_libraries(cfqm_headers INTERFACE CGAL::CGAL CGAL::Eigen3_support)
  add_library(CGAL::Cross_field_quad_meshing ALIAS cfqm_headers)
endif()
file(GLOB CFQM_EXAMPLES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${CFQM_EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  create_single_source_cgal_program("${src}")
  target_link_libraries(${name} PRIVATE CGAL::Cross_field_quad_meshing)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endforeach()

# The examples that run the whole pipeline are run by ctest too, writing into the build folder: each exits
# non-zero when it throws or when its quad mesh's interior irregular vertices are not the singularities.
if(BUILD_TESTING)
  add_test(NAME example_quad_mesh_planar_domain
           COMMAND quad_mesh_planar_domain ${CMAKE_CURRENT_SOURCE_DIR}/data/plate4holes.poly 0.05
                   ${CMAKE_CURRENT_BINARY_DIR}/quad_mesh_planar_domain.off)
  add_test(NAME example_quad_mesh_surface
           COMMAND quad_mesh_surface - 0.05 ${CMAKE_CURRENT_BINARY_DIR}/quad_mesh_surface.off)
endif()
