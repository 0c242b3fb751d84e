# semireg::multires — Loop hierarchy on a base mesh: refinement, resampling, analysis,
# synthesis, the .smr file (paper §4). Uses semireg::domain, never the reverse.
add_library(semireg_multires SHARED)
add_library(semireg::multires ALIAS semireg_multires)
set_target_properties(semireg_multires PROPERTIES EXPORT_NAME multires OUTPUT_NAME semireg_multires)

target_sources(semireg_multires PRIVATE
  src/frames.cpp
  # refinement, analysis, synthesis, hierarchy file
  src/loop_refiner.cpp
  src/crease_tags.cpp
  src/synthesis.cpp
  src/analysis.cpp
  src/hierarchy.cpp
  src/hierarchy_io.cpp
  src/edit.cpp
  src/usd_writer.cpp  # .usda export, no USD dependency
  # resampling, simplified base, conversion
  src/resample.cpp
  src/repair.cpp  # fold-free finest level (issue 11)
  src/base_interpolation.cpp  # the first shooting surface's control points
  src/convert.cpp
  src/convert_options.cpp  # the user-facing options, described once; the provenance
  src/convert_base.cpp  # the decomposition base (its own TU: see convert.hpp)
)

target_include_directories(semireg_multires PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(semireg_multires
  PUBLIC semireg::domain Eigen3::Eigen
  PRIVATE TBB::tbb OpenSubdiv::osdCPU Ceres::ceres SuiteSparse::CHOLMOD
          OpenMeshCore OpenMeshTools nlohmann_json::nlohmann_json)
semireg_warnings(semireg_multires)
target_link_options(semireg_multires PRIVATE -Wl,--no-undefined)

install(TARGETS semireg_multires EXPORT semiregTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
