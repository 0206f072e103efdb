# Benchmark programs (not tests): run by scripts/benchmark_*.sh, which print tables.
foreach(b bench_cross_field bench_quad_mesh bench_blocks)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${b}.cpp")
    add_executable(${b} ${b}.cpp)
    target_link_libraries(${b} PRIVATE CGAL::Cross_field_quad_meshing)
    set_target_properties(${b} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  endif()
endforeach()
