# libFuzzer targets, one per reader format (SEMIREG_FUZZ=ON, clang only). They compile
# SEMIREG_DOMAIN_IO_SOURCES directly (no libdomain, no CGAL), once, into an object library.
# scripts/test.sh builds them in build-fuzz with CC=clang CXX=clang++ and runs each for a few
# seconds on fuzz/corpus/<format>.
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
