# GoogleTest suite, run through CTest. Labels: every test gets its area label
# (domain, multires, tools); long-running ones also get `slow`, which the default
# run (README: scripts/test.sh) excludes.
find_package(GTest REQUIRED)
include(GoogleTest)

# Support library: the mesh catalog over data/meshes and procedural shapes.
add_library(semireg_test_support STATIC
  support/paths.cpp
)
target_include_directories(semireg_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(semireg_test_support PUBLIC semireg::domain GTest::gtest)
target_compile_definitions(semireg_test_support PUBLIC
  SEMIREG_MESH_DIR="${PROJECT_SOURCE_DIR}/data/meshes"
  SEMIREG_TOOL_PATH="$<TARGET_FILE:semireg>")
add_dependencies(semireg_test_support semireg)

# semireg_add_test(NAME SOURCES src... [LIBS lib...] [LABELS label...])
function(semireg_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE semireg_test_support ${T_LIBS} GTest::gtest_main)
  semireg_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

# --- libdomain
semireg_add_test(simplify_curves_test SOURCES domain/simplify_curves_test.cpp LABELS domain)
semireg_add_test(triangulate_test SOURCES domain/triangulate_test.cpp LABELS domain)
semireg_add_test(base_mesh_test SOURCES domain/base_mesh_test.cpp LABELS domain)
# decomposition stages 1-3 (cut, parameterize, shape image)
semireg_add_test(cut_test SOURCES domain/cut_test.cpp LABELS domain)
semireg_add_test(parameterize_test SOURCES domain/parameterize_test.cpp LABELS domain)
semireg_add_test(shape_image_test SOURCES domain/shape_image_test.cpp LABELS domain)
semireg_add_test(quantize_test SOURCES domain/quantize_test.cpp LABELS domain)
semireg_add_test(edge_curves_test SOURCES domain/edge_curves_test.cpp LABELS domain)
semireg_add_test(surface_query_test SOURCES domain/surface_query_test.cpp LIBS TBB::tbb LABELS domain)
semireg_add_test(compare_test SOURCES domain/compare_test.cpp LIBS TBB::tbb nlohmann_json::nlohmann_json LABELS domain)
semireg_add_test(simplify_test SOURCES domain/simplify_test.cpp LABELS domain)
# --- libmultires
semireg_add_test(frames_test SOURCES multires/frames_test.cpp LIBS semireg::multires LABELS multires)
semireg_add_test(loop_refiner_test SOURCES multires/loop_refiner_test.cpp LIBS semireg::multires OpenSubdiv::osdCPU LABELS multires)
semireg_add_test(analysis_test SOURCES multires/analysis_test.cpp LIBS semireg::multires LABELS multires)
semireg_add_test(hierarchy_io_test SOURCES multires/hierarchy_io_test.cpp LIBS semireg::multires LABELS multires)
semireg_add_test(resample_test SOURCES multires/resample_test.cpp LIBS semireg::multires TBB::tbb LABELS multires)
# --- tools
semireg_add_test(compare_tool_test SOURCES tools/compare_tool_test.cpp LIBS nlohmann_json::nlohmann_json LABELS tools)
semireg_add_test(levels_test SOURCES tools/levels_test.cpp LIBS semireg::multires LABELS tools)
