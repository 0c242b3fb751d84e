cmake_minimum_required(VERSION 3.20)
project(semireg VERSION 0.1.0 LANGUAGES CXX)

# Release by default: CGAL and Embree are slow without optimisation, and CGAL warns.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SEMIREG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SEMIREG_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SEMIREG_FUZZ "Build libFuzzer targets for the mesh readers (needs clang)" OFF)
option(SEMIREG_WERROR "Warnings in the project's own targets are errors (-Werror)" ON)

find_program(SEMIREG_CCACHE ccache)
if(SEMIREG_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${SEMIREG_CCACHE}")
endif()

if(SEMIREG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(cmake/SemiregDependencies.cmake)

# Warnings per target, not globally: dependency headers stay quiet. The project's own targets
# build without a warning (GCC 12, Release), and -Werror keeps it so.
function(semireg_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                           $<$<BOOL:${SEMIREG_WERROR}>:-Werror>)
endfunction()

add_subdirectory(libdomain)
add_subdirectory(libmultires)
add_subdirectory(tools)

if(SEMIREG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SEMIREG_FUZZ)
  add_subdirectory(fuzz)  # libFuzzer targets for the readers (clang)
endif()

# Package config so another CMake project can find_package(semireg) and link semireg::multires.
include(CMakePackageConfigHelpers)
install(EXPORT semiregTargets NAMESPACE semireg:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/semireg)
configure_package_config_file(cmake/semiregConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/semiregConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/semireg)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/semiregConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/semiregConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/semiregConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/semireg)
