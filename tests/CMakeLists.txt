# GoogleTest suite, run through CTest. Labels: every test gets its area label
# (domain, multires, tools); long-running ones also get `slow`, which the default
# run (README: scripts/test.sh) excludes.
find_package(GTest REQUIRED)
include(GoogleTest)

# The procedural test shapes (support/shapes.hpp), one factory for every test: headers of
# libdomain and Eigen only, so the sanitizer tests link it next to semireg_domain_io.
add_library(semireg_test_shapes STATIC support/shapes.cpp)
target_include_directories(semireg_test_shapes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/libdomain/include)
target_link_libraries(semireg_test_shapes PUBLIC Eigen3::Eigen)
semireg_warnings(semireg_test_shapes)

# Support library: the mesh catalog over data/meshes, paths, tool runs; and the shapes.
add_library(semireg_test_support STATIC
  support/paths.cpp
  support/mesh_catalog.cpp
  support/tool_run.cpp
)
target_include_directories(semireg_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(semireg_test_support PUBLIC semireg::domain semireg_test_shapes GTest::gtest)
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
  gtest_discover_tests(${name} TEST_LIST ${name}_TESTS DISCOVERY_TIMEOUT 60)
  # gtest_discover_tests flattens list-valued PROPERTIES (LABELS "multires;slow" would arrive as
  # LABELS multires + a stray "slow"), so the labels are set by a second include file that runs
  # after the discovered list: every label arrives and `ctest -LE slow` really skips slow tests.
  set(label_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${label_file}"
    "foreach(t IN LISTS ${name}_TESTS)\n  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${T_LABELS}\")\nendforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${label_file}")
endfunction()

# --- libdomain
# foundation: mesh io, validation, topology (catalog_counts_test is the one CGAL test TU)
semireg_add_test(mesh_io_test SOURCES domain/mesh_io_test.cpp LABELS domain)
semireg_add_test(obj_tags_test SOURCES domain/obj_tags_test.cpp LABELS domain)
semireg_add_test(validate_test SOURCES domain/validate_test.cpp LIBS nlohmann_json::nlohmann_json LABELS domain)
semireg_add_test(memory_budget_test SOURCES domain/memory_budget_test.cpp LABELS domain)
semireg_add_test(topology_test SOURCES domain/topology_test.cpp LABELS domain)
# topology_test also checks libdomain's internal edge table (src/mesh/mesh_graph.hpp)
target_include_directories(topology_test PRIVATE ${PROJECT_SOURCE_DIR}/libdomain/src)
semireg_add_test(catalog_counts_test SOURCES domain/catalog_counts_test.cpp LIBS CGAL::CGAL LABELS domain)
if(SEMIREG_SANITIZE)
  # The io/validate tests on libdomain's I/O foundation (semireg_domain_io: no CGAL), so this
  # target needs no full libdomain.
  add_executable(io_sanitize_test
    domain/mesh_io_test.cpp domain/validate_test.cpp domain/topology_test.cpp
    support/paths.cpp)
  target_include_directories(io_sanitize_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/libdomain/src)
  target_compile_definitions(io_sanitize_test PRIVATE
    SEMIREG_MESH_DIR="${PROJECT_SOURCE_DIR}/data/meshes" SEMIREG_TOOL_PATH="")
  target_link_libraries(io_sanitize_test PRIVATE semireg_domain_io semireg_test_shapes
                        nlohmann_json::nlohmann_json GTest::gtest_main)
  gtest_discover_tests(io_sanitize_test TEST_PREFIX "sanitize." PROPERTIES LABELS "domain;sanitize"
                       DISCOVERY_TIMEOUT 60)
  # The decomposition under the sanitizers: the observer tests and the any-topology tests (small
  # procedural and catalog inputs; scripts/test.sh picks the small ones). Links libdomain
  # (built with the sanitizers too), not the tool, so the sanitizer build stays libdomain-sized.
  add_executable(decompose_sanitize_test
    domain/decompose_observer_test.cpp domain/decompose_topology_test.cpp
    support/paths.cpp)
  target_include_directories(decompose_sanitize_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(decompose_sanitize_test PRIVATE
    SEMIREG_MESH_DIR="${PROJECT_SOURCE_DIR}/data/meshes" SEMIREG_TOOL_PATH="")
  target_link_libraries(decompose_sanitize_test PRIVATE semireg::domain semireg_test_shapes
                        GTest::gtest_main)
  gtest_discover_tests(decompose_sanitize_test TEST_PREFIX "sanitize." PROPERTIES
                       LABELS "domain;sanitize" DISCOVERY_TIMEOUT 60)
endif()
# decomposition stages 1-3 (cut, parameterize, shape image)
semireg_add_test(cut_test SOURCES domain/cut_test.cpp LABELS domain)
semireg_add_test(cut_connectivity_test SOURCES domain/cut_connectivity_test.cpp LABELS domain)
semireg_add_test(parameterize_test SOURCES domain/parameterize_test.cpp LABELS domain)
semireg_add_test(param_solver_test SOURCES domain/param_solver_test.cpp LABELS domain)
semireg_add_test(shape_image_test SOURCES domain/shape_image_test.cpp LABELS domain)
semireg_add_test(quantize_test SOURCES domain/quantize_test.cpp LABELS domain)
semireg_add_test(edge_curves_test SOURCES domain/edge_curves_test.cpp LABELS domain)
semireg_add_test(simplify_curves_test SOURCES domain/simplify_curves_test.cpp LABELS domain)
semireg_add_test(triangulate_test SOURCES domain/triangulate_test.cpp LABELS domain)
semireg_add_test(base_mesh_test SOURCES domain/base_mesh_test.cpp LABELS domain)
# issue 12: flips and on-surface moves of the base, the epsilon search for --base-faces (about 20
# decompositions of mushroom: 36-69 s at load 20 on the 2 cores; not timed idle)
semireg_add_test(base_shape_test SOURCES domain/base_shape_test.cpp LABELS domain)
semireg_add_test(surface_query_test SOURCES domain/surface_query_test.cpp LIBS TBB::tbb LABELS domain)
semireg_add_test(compare_test SOURCES domain/compare_test.cpp LIBS TBB::tbb nlohmann_json::nlohmann_json LABELS domain)
semireg_add_test(mesh_quality_test SOURCES domain/mesh_quality_test.cpp LABELS domain)
# any topology (issue 5): cut graphs, components, ABF++
semireg_add_test(cut_graph_test SOURCES domain/cut_graph_test.cpp LABELS domain)
semireg_add_test(abf_test SOURCES domain/abf_test.cpp LABELS domain)
semireg_add_test(components_test SOURCES domain/components_test.cpp LABELS domain)
semireg_add_test(abf_compare_test SOURCES domain/abf_compare_test.cpp LABELS domain slow bench)
semireg_add_test(simplify_test SOURCES domain/simplify_test.cpp LABELS domain)
semireg_add_test(crease_detection_test SOURCES domain/crease_detection_test.cpp LABELS domain)
semireg_add_test(zoom_lens_test SOURCES domain/zoom_lens_test.cpp LABELS domain)
semireg_add_test(decompose_observer_test SOURCES domain/decompose_observer_test.cpp LABELS domain)
# --- libmultires
semireg_add_test(frames_test SOURCES multires/frames_test.cpp LIBS semireg::multires LABELS multires)
semireg_add_test(loop_refiner_test SOURCES multires/loop_refiner_test.cpp LIBS semireg::multires OpenSubdiv::osdCPU LABELS multires)
# crease and corner tags: refiner vs OpenSubdiv, inherited tags, creased cube, .smr (issue 12)
semireg_add_test(creases_test SOURCES multires/creases_test.cpp LIBS semireg::multires OpenSubdiv::osdCPU LABELS multires)
target_compile_definitions(creases_test PRIVATE SEMIREG_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# hand-written Loop masks: an oracle independent of OpenSubdiv (issue 18)
semireg_add_test(loop_masks_test SOURCES multires/loop_masks_test.cpp LIBS semireg::multires LABELS multires)
semireg_add_test(analysis_test SOURCES multires/analysis_test.cpp LIBS semireg::multires LABELS multires)
semireg_add_test(hierarchy_io_test SOURCES multires/hierarchy_io_test.cpp LIBS semireg::multires LABELS multires)
semireg_add_test(hierarchy_edit_test SOURCES multires/hierarchy_edit_test.cpp LIBS semireg::multires LABELS multires)
semireg_add_test(usd_writer_test SOURCES multires/usd_writer_test.cpp LIBS semireg::multires LABELS multires)
semireg_add_test(analysis_bench_test SOURCES multires/analysis_bench_test.cpp LIBS semireg::multires LABELS "multires;slow;bench")
semireg_add_test(resample_test SOURCES multires/resample_test.cpp LIBS semireg::multires TBB::tbb LABELS multires)
semireg_add_test(repair_test SOURCES multires/repair_test.cpp LIBS semireg::multires LABELS multires)
semireg_add_test(boolean_union_test SOURCES multires/boolean_union_test.cpp LIBS semireg::multires CGAL::CGAL LABELS multires)
# Not a test: classes the finest level's self-intersecting pairs (docs/finest_table.md section 10).
add_executable(finest_pairs_diagnosis multires/finest_pairs_diagnosis.cpp)
target_link_libraries(finest_pairs_diagnosis PRIVATE semireg::multires)
semireg_warnings(finest_pairs_diagnosis)
semireg_add_test(convert_test SOURCES multires/convert_test.cpp LIBS semireg::multires nlohmann_json::nlohmann_json LABELS multires)
# creases end to end: cube.off (default run), fandisk near-edge vs smooth (slow) (issue 12)
semireg_add_test(convert_creases_test SOURCES multires/convert_creases_test.cpp LIBS semireg::multires LABELS multires)
semireg_add_test(convert_creases_slow_test SOURCES multires/convert_creases_test.cpp LIBS semireg::multires LABELS "multires;slow")
target_compile_definitions(convert_creases_slow_test PRIVATE SEMIREG_CREASES_SLOW=1)
semireg_add_test(option_tables_test SOURCES multires/option_tables_test.cpp LIBS semireg::multires nlohmann_json::nlohmann_json LABELS multires)
# bunny00 at L = 6, three bases (issue 4's bounds; in the default run since issue 18)
semireg_add_test(convert_quality_test SOURCES multires/convert_quality_test.cpp LIBS semireg::multires LABELS multires)
# --- tools
semireg_add_test(levels_test SOURCES tools/levels_test.cpp LIBS semireg::multires LABELS tools)
semireg_add_test(edit_test SOURCES tools/edit_test.cpp LIBS semireg::multires nlohmann_json::nlohmann_json LABELS tools)
semireg_add_test(export_test SOURCES tools/export_test.cpp LIBS semireg::multires LABELS tools)
semireg_add_test(creases_tool_test SOURCES tools/creases_tool_test.cpp LIBS semireg::domain LABELS tools)
# The export read by TinyUSDZ (WebAssembly) in headless Chromium (docs/export.md): registered when
# /usr/bin/chromium, node and build/browser/node_modules (scripts/setup.sh) are there.
find_program(SEMIREG_NODE node)
set(semireg_browser_modules "${CMAKE_BINARY_DIR}/browser/node_modules")
if(SEMIREG_NODE AND EXISTS /usr/bin/chromium AND EXISTS "${semireg_browser_modules}/tinyusdz/tinyusdz.wasm"
   AND EXISTS "${semireg_browser_modules}/playwright-core/index.mjs")
  add_test(NAME export_tinyusdz
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser/export_check.sh $<TARGET_FILE:semireg>
                   ${semireg_browser_modules} ${PROJECT_SOURCE_DIR}/data/meshes/mushroom.off
                   ${PROJECT_SOURCE_DIR}/data/meshes/cube.off)
  set_tests_properties(export_tinyusdz PROPERTIES LABELS browser TIMEOUT 120)
endif()
# The HTML report (convert --html) in headless Chromium (docs/report.md): needs the viewer's
# three.js built in (tools/CMakeLists.txt) and playwright-core. Pages and screenshots of every
# section stay in build/tests/report_check/.
if(SEMIREG_NODE AND EXISTS /usr/bin/chromium AND semireg_three_dir
   AND EXISTS "${semireg_browser_modules}/playwright-core/index.mjs")
  add_test(NAME report_browser
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_check.sh $<TARGET_FILE:semireg>
                   ${semireg_browser_modules} ${CMAKE_CURRENT_BINARY_DIR}/report_check
                   ${PROJECT_SOURCE_DIR}/data/meshes/mushroom.off
                   ${PROJECT_SOURCE_DIR}/data/meshes/fandisk.off)
  set_tests_properties(report_browser PROPERTIES LABELS browser TIMEOUT 300)
endif()
semireg_add_test(compare_tool_test SOURCES tools/compare_tool_test.cpp LIBS nlohmann_json::nlohmann_json LABELS tools)
semireg_add_test(memory_limit_test SOURCES tools/memory_limit_test.cpp LABELS tools)
semireg_add_test(info_test SOURCES tools/info_test.cpp LIBS nlohmann_json::nlohmann_json LABELS tools)
semireg_add_test(convert_tool_test SOURCES tools/convert_tool_test.cpp LIBS semireg::multires nlohmann_json::nlohmann_json LABELS tools)
semireg_add_test(html_report_test SOURCES tools/html_report_test.cpp LIBS semireg::multires nlohmann_json::nlohmann_json LABELS tools)
# decomposition end to end (issue 3): mushroom, and every catalog mesh in scope with the
# decomposition's and the hierarchy's defaults (in the default run since issue 18)
semireg_add_test(decompose_test SOURCES domain/decompose_test.cpp LABELS domain)
semireg_add_test(decompose_catalog_test SOURCES domain/decompose_test.cpp LIBS semireg::multires LABELS domain)
target_compile_definitions(decompose_catalog_test PRIVATE SEMIREG_DECOMPOSE_CATALOG=1)
# a larger epsilon never gives more base faces: the crossing refinement, fandisk and part (~4 s)
semireg_add_test(epsilon_monotone_test SOURCES domain/epsilon_monotone_test.cpp LABELS domain)
# any topology (issue 5): genus 1, 3 boundary loops, two components, a tiny component as is
semireg_add_test(decompose_topology_test SOURCES domain/decompose_topology_test.cpp LABELS domain)
semireg_add_test(decompose_tool_test SOURCES tools/decompose_tool_test.cpp LIBS nlohmann_json::nlohmann_json LABELS tools)
# The .smr layout and synthesis convention read by an independent Python reader written from
# docs/format.md (struct only, no semireg code): a mesh with a boundary, one with colours (and
# QEM's crease tags), and fandisk with crease and corner tags (OpenSubdiv's infinitely sharp rules).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(smr_case IN ITEMS "mushroom|mushroom.off|--levels;3" "cactus_colours|cactus.off|--levels;3;--domain;simplify"
                          "fandisk_creases|fandisk.off|--levels;3")
  string(REPLACE "|" ";" smr_fields "${smr_case}")
  list(GET smr_fields 0 smr_name)
  list(GET smr_fields 1 smr_mesh)
  list(SUBLIST smr_fields 2 -1 smr_args)
  add_test(NAME SmrIndependentReader.${smr_name}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/tools/smr_reader.py $<TARGET_FILE:semireg>
                   ${PROJECT_SOURCE_DIR}/data/meshes/${smr_mesh} ${CMAKE_CURRENT_BINARY_DIR}/smr_reader_${smr_name}
                   ${smr_args})
  set_tests_properties(SmrIndependentReader.${smr_name} PROPERTIES LABELS tools)
endforeach()
semireg_add_test(output_safety_test SOURCES tools/output_safety_test.cpp LABELS tools)
semireg_add_test(messages_test SOURCES tools/messages_test.cpp LIBS nlohmann_json::nlohmann_json LABELS tools)
semireg_add_test(warnings_test SOURCES tools/warnings_test.cpp LIBS nlohmann_json::nlohmann_json LABELS tools)
# docs/any_topology.md §7: decompose + convert on every catalog file, outcome counts checked
# (135 convert, 7 named clean exit 4, 12 exit 3, no timeout). One process, 2.5-5 min on one core
# (146 s at load ≈ 2, 303 s at load ≈ 6), so it runs in the default suite beside the rest at -j2.
add_test(NAME TopologySweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/topology_sweep_check.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/topology_sweep.md)
set_tests_properties(TopologySweep PROPERTIES LABELS "sweep;tools" TIMEOUT 1500)
# docs/batch.md: semireg batch end to end (30 catalog meshes + a broken one, --jobs 2, a kill
# midway and the resume, rows against single conversions).
add_test(NAME BatchTool
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/batch_test.sh $<TARGET_FILE:semireg>
                 ${PROJECT_SOURCE_DIR}/data/meshes ${CMAKE_CURRENT_BINARY_DIR}/batch_test)
set_tests_properties(BatchTool PROPERTIES LABELS tools TIMEOUT 600)
# docs/editing.md's pictures: bench/move_cage.py's cage edit is accepted by --replace-level and
# bench/render_mesh.py draws both panels (a few seconds; skipped, exit 77, without numpy).
add_test(NAME RenderEdit
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/render_edit_test.sh $<TARGET_FILE:semireg>
                 ${PROJECT_SOURCE_DIR}/data/meshes ${CMAKE_CURRENT_BINARY_DIR}/render_edit_test)
set_tests_properties(RenderEdit PROPERTIES LABELS tools TIMEOUT 300 SKIP_RETURN_CODE 77)
# docs/batch.md: semireg batch --slurm on a one-node cluster started by the test (munge and
# slurm-wlm from scripts/setup.sh; skipped, exit 77, where they are not installed).
add_test(NAME SlurmBatch
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_batch_test.sh $<TARGET_FILE:semireg>
                 ${PROJECT_SOURCE_DIR}/data/meshes)
set_tests_properties(SlurmBatch PROPERTIES LABELS "slurm;tools" TIMEOUT 600 SKIP_RETURN_CODE 77)
# Issue 11: every catalog mesh that converts (defaults, L = 5) gives a finest level that, welded
# at exactly coincident vertices, keeps the input's Euler characteristic, boundary loops and
# components (bench/weld_sweep.py; exit 1 on a miss). Tens of minutes on 2 cores (18-27 min at
# load 9-22): slow. docs/weld_sweep.md has the catalog table (121 of 133 before the coincident-sample
# fixes, 132 of 133 after the first, the remaining one fixed since).
add_test(NAME WeldSweep
         COMMAND python3 ${PROJECT_SOURCE_DIR}/bench/weld_sweep.py --tool $<TARGET_FILE:semireg>
                 --mesh-dir ${PROJECT_SOURCE_DIR}/data/meshes --out ${CMAKE_CURRENT_BINARY_DIR}/weld
                 --levels 5 --timeout 120)
set_tests_properties(WeldSweep PROPERTIES LABELS "slow;tools" TIMEOUT 7200)
