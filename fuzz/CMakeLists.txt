# libFuzzer targets, one per reader format and one for the .smr reader (SEMIREG_FUZZ=ON, clang
# only). They compile SEMIREG_DOMAIN_IO_SOURCES directly (no libdomain, no CGAL), once, into an
# object library. scripts/test.sh builds them in build-fuzz with CC=clang CXX=clang++ and runs
# each for a few seconds on fuzz/corpus/<format>.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SEMIREG_FUZZ needs clang (configure with CC=clang CXX=clang++)")
endif()
set(_san -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
add_library(semireg_fuzz_io OBJECT ${SEMIREG_DOMAIN_IO_SOURCES})
target_include_directories(semireg_fuzz_io PUBLIC ${PROJECT_SOURCE_DIR}/libdomain/include
                           ${PROJECT_SOURCE_DIR}/libdomain/src)
target_compile_options(semireg_fuzz_io PUBLIC ${_san} -fsanitize=fuzzer-no-link)
target_link_libraries(semireg_fuzz_io PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
foreach(fmt off obj ply stl)
  add_executable(fuzz_${fmt} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${fmt} PRIVATE SEMIREG_FUZZ_EXT=".${fmt}")
  target_link_libraries(fuzz_${fmt} PRIVATE semireg_fuzz_io)
  target_link_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# The .smr reader: the hierarchy sources of libmultires compiled here with the sanitizers, linked
# against the (uninstrumented) OpenSubdiv, TBB, Ceres and CHOLMOD they use. Seeds in
# fuzz/corpus/smr: `semireg convert M --domain simplify --levels L` of small catalog meshes
# (tetrahedron L=1 and 3, pyramid L=4, cube-ouvert L=3 (boundary), colored_tetra.ply L=3
# (colours), mpi_triang L=2, eight L=2), two of them also without the control-point block; all
# version 1 (before the crease section) but creased_cube_L2 (cube.off --tag-base-creases 40, v2).
set(_mr ${PROJECT_SOURCE_DIR}/libmultires/src)
add_executable(fuzz_smr fuzz_smr.cpp ${_mr}/frames.cpp ${_mr}/loop_refiner.cpp ${_mr}/synthesis.cpp
               ${_mr}/analysis.cpp ${_mr}/hierarchy.cpp ${_mr}/hierarchy_io.cpp)
target_include_directories(fuzz_smr PRIVATE ${PROJECT_SOURCE_DIR}/libmultires/include)
target_link_libraries(fuzz_smr PRIVATE semireg_fuzz_io TBB::tbb OpenSubdiv::osdCPU Ceres::ceres
                      SuiteSparse::CHOLMOD)
target_link_options(fuzz_smr PRIVATE -fsanitize=fuzzer,address,undefined)
