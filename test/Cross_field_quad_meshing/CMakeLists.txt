# CGAL-style test programs: each is a plain main() with assertions, run by ctest in a copy of this
# folder (so data/ is reachable by relative path). Compiling a CGAL translation unit takes close to a
# minute on two cores, so related checks share one program.
cmake_minimum_required(VERSION 3.12...3.25)
project(Cross_field_quad_meshing_Tests)

find_package(CGAL REQUIRED)
if(NOT TARGET CGAL::Cross_field_quad_meshing)   # configured on its own
  find_package(Eigen3 3.3 REQUIRED)
  include(CGAL_Eigen3_support)
  add_library(cfqm_headers INTERFACE)
  target_include_directories(cfqm_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/../../include)
  target_link_libraries(cfqm_headers INTERFACE CGAL::CGAL CGAL::Eigen3_support)
  add_library(CGAL::Cross_field_quad_meshing ALIAS cfqm_headers)
endif()
if(NOT DEFINED CFQM_SHARED_DIR)
  set(CFQM_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../../shared")
endif()

foreach(t test_io test_domain test_cross_field test_blocks test_quad_mesh)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp")
    create_single_source_cgal_program("${t}.cpp")
    target_link_libraries(${t} PRIVATE CGAL::Cross_field_quad_meshing)
    # Release defines NDEBUG, which would silence every assert: keep them in tests.
    target_compile_options(${t} PRIVATE -Wall -Wextra -UNDEBUG)
    target_compile_definitions(${t} PRIVATE "CFQM_SHARED_DIR=\"${CFQM_SHARED_DIR}\"")
  endif()
endforeach()

# End-to-end checks of the command-line program (exit codes, messages, no half-written files).
if(TARGET cfqm AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh")
  add_test(NAME cli_end_to_end
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:cfqm>
                   ${CMAKE_CURRENT_SOURCE_DIR}/data ${CFQM_SHARED_DIR})
  set_tests_properties(cli_end_to_end PROPERTIES SKIP_RETURN_CODE 77)
endif()
