# The `cfqm` command-line program (build/bin/cfqm). It may use Boost.Program_options and
# nlohmann-json beyond the library's own dependencies.
find_package(Boost 1.70 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 REQUIRED)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/cfqm.cpp")
  add_executable(cfqm cfqm.cpp)
  target_link_libraries(cfqm PRIVATE CGAL::Cross_field_quad_meshing Boost::program_options nlohmann_json::nlohmann_json)
  target_compile_options(cfqm PRIVATE -Wall -Wextra)
  set_target_properties(cfqm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
