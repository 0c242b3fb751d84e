# Every dependency, found the way ../shared/docs/stack-facts.md verified on bookworm.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)   # NO_MODULE: CGAL's FindEigen3 makes no Eigen3::Eigen
find_package(TBB REQUIRED)

# OpenSubdiv's Debian config references static libraries that are not shipped: own target.
find_path(OSD_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
find_library(OSD_CPU_LIBRARY osdCPU REQUIRED)
if(NOT TARGET OpenSubdiv::osdCPU)
  add_library(OpenSubdiv::osdCPU SHARED IMPORTED)
  set_target_properties(OpenSubdiv::osdCPU PROPERTIES IMPORTED_LOCATION "${OSD_CPU_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${OSD_INCLUDE_DIR}")
endif()

find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)                   # CGAL::Eigen3_support (parameterizers need it)
find_package(OpenMesh CONFIG REQUIRED)         # CONFIG: CGAL put its own FindOpenMesh on the path

# OIIO's target names /usr/include/opencv4, absent without libopencv-dev: filter it out.
find_package(OpenImageIO REQUIRED)
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_inc EXCLUDE REGEX "opencv4")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}")

find_package(embree 3 REQUIRED)                # target: embree (no namespace)
find_package(Ceres REQUIRED)                   # Ceres::ceres, and SuiteSparse::CHOLMOD
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
