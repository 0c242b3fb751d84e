# libFuzzer targets, one per reader format and one for the .smr reader (SEMIREG_FUZZ=ON, clang
# only). They link libdomain's I/O foundation, the object library semireg_domain_io (no CGAL),
# compiled here with the sanitizers and libFuzzer's coverage. scripts/test.sh builds them in
# build-fuzz with CC=clang CXX=clang++ and runs each for a few seconds on fuzz/corpus/<format>.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SEMIREG_FUZZ needs clang (configure with CC=clang CXX=clang++)")
endif()
set(_san -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
target_compile_options(semireg_domain_io PUBLIC ${_san} -fsanitize=fuzzer-no-link)
# The readers' private helpers (io_detail.hpp) for fuzz_reader.cpp.
target_include_directories(semireg_domain_io INTERFACE ${PROJECT_SOURCE_DIR}/libdomain/src)
foreach(fmt off obj ply stl)
  add_executable(fuzz_${fmt} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${fmt} PRIVATE SEMIREG_FUZZ_EXT=".${fmt}")
  target_link_libraries(fuzz_${fmt} PRIVATE semireg_domain_io)
  target_link_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# The .smr reader: the hierarchy sources of libmultires compiled here with the sanitizers, linked
# against the (uninstrumented) OpenSubdiv, TBB, Ceres and CHOLMOD they use. Seeds in
# fuzz/corpus/smr: `semireg convert M --domain simplify --levels L` of small catalog meshes
# (tetrahedron L=1 and 3, pyramid L=4, cube-ouvert L=3 (boundary), colored_tetra.ply L=3
# (colours), mpi_triang L=2, eight L=2), two of them also without the control-point block.
set(_mr ${PROJECT_SOURCE_DIR}/libmultires/src)
add_executable(fuzz_smr fuzz_smr.cpp ${_mr}/frames.cpp ${_mr}/loop_refiner.cpp ${_mr}/synthesis.cpp
               ${_mr}/analysis.cpp ${_mr}/hierarchy.cpp ${_mr}/hierarchy_io.cpp)
target_include_directories(fuzz_smr PRIVATE ${PROJECT_SOURCE_DIR}/libmultires/include)
target_link_libraries(fuzz_smr PRIVATE semireg_domain_io TBB::tbb OpenSubdiv::osdCPU Ceres::ceres
                      SuiteSparse::CHOLMOD)
target_link_options(fuzz_smr PRIVATE -fsanitize=fuzzer,address,undefined)
