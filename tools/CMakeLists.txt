# The HTML report (convert --html, semireg report) inlines three.js, vendored at build time from
# the npm package scripts/setup.sh installs into build/browser (pinned: the page is tested with
# it). Without it the report is still written, and says the 3D viewer was not built in.
set(SEMIREG_THREE_VERSION 0.187.0)
set(SEMIREG_THREE_DIR "${CMAKE_BINARY_DIR}/browser/node_modules/three" CACHE PATH
    "three.js ${SEMIREG_THREE_VERSION} (npm package folder) inlined into the HTML report")
set(semireg_three_dir "")
if(EXISTS "${SEMIREG_THREE_DIR}/package.json")
  file(READ "${SEMIREG_THREE_DIR}/package.json" semireg_three_pkg)
  string(JSON semireg_three_found GET "${semireg_three_pkg}" version)
  if(semireg_three_found STREQUAL SEMIREG_THREE_VERSION)
    set(semireg_three_dir "${SEMIREG_THREE_DIR}")
  else()
    message(WARNING "three.js ${semireg_three_found} in ${SEMIREG_THREE_DIR}, the report needs "
                    "${SEMIREG_THREE_VERSION}: reports get no 3D viewer (run scripts/setup.sh)")
  endif()
else()
  message(STATUS "three.js not found in ${SEMIREG_THREE_DIR}: HTML reports get no 3D viewer "
                 "(scripts/setup.sh installs it)")
endif()
set(semireg_three_dir "${semireg_three_dir}" PARENT_SCOPE)  # tests/: the browser check needs it
set(semireg_report_inputs ${CMAKE_CURRENT_SOURCE_DIR}/semireg/report_template.html)
if(semireg_three_dir)
  list(APPEND semireg_report_inputs ${semireg_three_dir}/build/three.core.js
       ${semireg_three_dir}/build/three.module.js
       ${semireg_three_dir}/examples/jsm/controls/OrbitControls.js)
endif()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/semireg/report_template.html
          -DTHREE_DIR=${semireg_three_dir} -DTHREE_VERSION=$<$<BOOL:${semireg_three_dir}>:${SEMIREG_THREE_VERSION}>
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_report_assets.cmake
  DEPENDS ${semireg_report_inputs} ${PROJECT_SOURCE_DIR}/cmake/embed_report_assets.cmake
  COMMENT "Embedding the HTML report template and three.js")

# The `semireg` command: one executable, one file per subcommand (each registers itself).
add_executable(semireg
  semireg/main.cpp
  semireg/command.cpp
  semireg/memory_option.cpp
  semireg/decompose_cli.cpp
  semireg/output_plan.cpp
  semireg/threads_option.cpp
  semireg/batch_plan.cpp
  semireg/batch_runner.cpp
  semireg/batch_slurm.cpp
  semireg/cmd_info.cpp
  semireg/cmd_levels.cpp
  semireg/cmd_edit.cpp
  semireg/cmd_export.cpp
  semireg/cmd_compare.cpp
  semireg/cmd_convert.cpp
  semireg/cmd_decompose.cpp
  semireg/cmd_report.cpp
  semireg/html_report.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
  semireg/cmd_batch.cpp
)
target_include_directories(semireg PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/semireg)
target_link_libraries(semireg PRIVATE semireg::multires semireg::domain CLI11::CLI11
                      nlohmann_json::nlohmann_json TBB::tbb)
semireg_warnings(semireg)
set_target_properties(semireg PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS semireg EXPORT semiregTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
