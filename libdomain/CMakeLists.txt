# semireg::domain — mesh I/O and validation, surface queries, and the image-space domain
# decomposition that produces the base mesh (paper §3).
configure_file(src/core/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
add_library(semireg_domain SHARED)
add_library(semireg::domain ALIAS semireg_domain)
set_target_properties(semireg_domain PROPERTIES EXPORT_NAME domain OUTPUT_NAME semireg_domain)

# The I/O foundation, its own CGAL-free target: mesh type, readers/writers, validation,
# topology, the progress sink and the version. An object library: its objects go into
# libsemireg_domain, and the sanitizer test (tests/CMakeLists.txt) and the fuzz targets
# (fuzz/CMakeLists.txt) link it without building the rest of libdomain. Keep it free of CGAL.
add_library(semireg_domain_io OBJECT
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh/mesh.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/atomic_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/input_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/core/memory_budget.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/core/progress.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/mesh_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/io_off.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/io_obj.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/io_ply.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/io_stl.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh/topology.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh/validate.cpp)
target_include_directories(semireg_domain_io
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(semireg_domain_io PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
semireg_warnings(semireg_domain_io)

target_sources(semireg_domain PRIVATE
  $<TARGET_OBJECTS:semireg_domain_io>
  # surface queries and the Metro distance
  src/query/surface_query.cpp
  src/query/compare.cpp
  src/query/mesh_quality.cpp  # fold statistics (issue 11)
  # decomposition (paper §3)
  src/decompose/quantize.cpp
  src/decompose/edge_curves.cpp
  src/dump/decomposition_dumps.cpp
  src/decompose/simplify_curves.cpp
  src/decompose/triangulate.cpp
  src/decompose/base_mesh.cpp
  src/decompose/base_shape.cpp  # flips and on-surface moves for 3D angles (issue 12)
  src/decompose/decompose.cpp
  src/decompose/decompose_size.cpp  # --base-faces: epsilon searched for a base size (issue 12)
  src/decompose/decompose_options.cpp  # the user-facing options, described once
  src/decompose/cut.cpp
  src/decompose/parameterize.cpp
  src/decompose/shape_image.cpp
  src/dump/image_io.cpp
  src/query/simplify.cpp
  # any topology (issue 5): cut graphs, components, ABF++
  src/decompose/cut_graph.cpp
  src/mesh/components.cpp
  src/decompose/abf.cpp
  src/decompose/zoom_lens.cpp  # §5 layered parameterization
  src/decompose/flat_domain.cpp  # stages 3-5 on one flat domain (main path and lenses)
  src/query/creases.cpp  # sharp features (issue 12)
  src/decompose/crease_alignment.cpp  # regions and base along the sharp curves
)

target_include_directories(semireg_domain PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)  # private headers by folder: "mesh/mesh_graph.hpp"
target_link_libraries(semireg_domain
  PUBLIC Eigen3::Eigen
  PRIVATE TBB::tbb embree OpenMeshCore OpenMeshTools ${CMAKE_DL_LIBS}
          CGAL::CGAL CGAL::Eigen3_support nlohmann_json::nlohmann_json
          SuiteSparse::CHOLMOD)  # parameterize.cpp: the fixed-border solves
semireg_warnings(semireg_domain)
# GCC 12 at -O3 sees a maybe-uninitialized value inside OpenMesh's property vectors (inlined
# from OpenMesh headers into simplify.cpp): reported, but not an error.
set_source_files_properties(src/query/simplify.cpp PROPERTIES COMPILE_OPTIONS
                            "$<$<BOOL:${SEMIREG_WERROR}>:-Wno-error=maybe-uninitialized>")
target_link_options(semireg_domain PRIVATE -Wl,--no-undefined)

# The PNG writer: the only OpenImageIO user, a module loaded by image_io.cpp on the first PNG
# (OpenImageIO's ~270 dependencies cost ~0.5 s at every process start otherwise).
add_library(semireg_png MODULE src/dump/png_plugin.cpp)
set_target_properties(semireg_png PROPERTIES OUTPUT_NAME semireg_png PREFIX "lib"
                      LIBRARY_OUTPUT_DIRECTORY $<TARGET_FILE_DIR:semireg_domain>)
target_link_libraries(semireg_png PRIVATE OpenImageIO::OpenImageIO)
semireg_warnings(semireg_png)
add_dependencies(semireg_domain semireg_png)
install(TARGETS semireg_png LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

install(TARGETS semireg_domain EXPORT semiregTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
