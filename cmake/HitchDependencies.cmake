# Every third-party dependency comes from Debian's packages (scripts/setup-debian.sh).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 QUIET CONFIG)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(CycloneDDS REQUIRED)  # framework/dds, the supervisor process, hitch monitor/command
find_package(OpenSSL REQUIRED)

if(NOT TARGET CLI11::CLI11)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  set_target_properties(CLI11::CLI11 PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${CLI11_INCLUDE_DIR})
endif()

# SuiteSparse 5.12 ships no CMake config on Debian: find headers and libraries ourselves.
find_path(SUITESPARSE_INCLUDE_DIR ldl.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib ldl amd cholmod suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY NAMES ${lib} REQUIRED)
  add_library(SuiteSparse::${lib} UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::${lib} PROPERTIES
    IMPORTED_LOCATION ${SUITESPARSE_${lib}_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${SUITESPARSE_INCLUDE_DIR})
endforeach()
set_property(TARGET SuiteSparse::ldl APPEND PROPERTY INTERFACE_LINK_LIBRARIES SuiteSparse::suitesparseconfig)
set_property(TARGET SuiteSparse::amd APPEND PROPERTY INTERFACE_LINK_LIBRARIES SuiteSparse::suitesparseconfig)
set_property(TARGET SuiteSparse::cholmod APPEND PROPERTY INTERFACE_LINK_LIBRARIES SuiteSparse::amd SuiteSparse::suitesparseconfig)

# IPOPT is the independent reference solver used by the tests.
pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)

if(HITCH_BUILD_BENCH AND NOT HITCH_SANITIZE)
  find_package(benchmark REQUIRED)
endif()

# matplotlib lives under Debian's interpreter; the python3 on PATH may be another one.
set(HITCH_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with matplotlib, for plots")
