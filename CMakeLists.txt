cmake_minimum_required(VERSION 3.20)

project(p3dt VERSION 0.1.0 LANGUAGES CXX)

# PROJECT_IS_TOP_LEVEL only exists from CMake 3.21 on, so compute it by hand.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(P3DT_IS_TOP_LEVEL ON)
else()
  set(P3DT_IS_TOP_LEVEL OFF)
endif()

# Default to an optimized build when we drive the build ourselves.  This has
# to happen before find_package(CGAL), which otherwise picks its own default.
get_property(P3DT_MULTI_CONFIG GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(P3DT_IS_TOP_LEVEL AND NOT P3DT_MULTI_CONFIG AND NOT CMAKE_BUILD_TYPE)
  message(STATUS "p3dt: no build type given, defaulting to Release")
  set(CMAKE_BUILD_TYPE Release CACHE STRING
      "Build type: Release, Debug, RelWithDebInfo or MinSizeRel" FORCE)
  set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS
               Release Debug RelWithDebInfo MinSizeRel)
endif()

option(P3DT_BUILD_TESTS      "Build the p3dt unit and packaging tests" ${P3DT_IS_TOP_LEVEL})
option(P3DT_BUILD_EXAMPLES   "Build the p3dt examples"                 ${P3DT_IS_TOP_LEVEL})
option(P3DT_BUILD_BENCHMARKS "Build the p3dt benchmarks"               ${P3DT_IS_TOP_LEVEL})

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# CGAL 5.5 is header-only; the CGAL::CGAL target carries GMP/MPFR and Boost.
find_package(CGAL REQUIRED)

# ---------------------------------------------------------------------------
# The library: header-only, exposed as an INTERFACE target.
# ---------------------------------------------------------------------------
add_library(p3dt INTERFACE)
add_library(p3dt::p3dt ALIAS p3dt)

target_include_directories(p3dt INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(p3dt INTERFACE cxx_std_17)
target_link_libraries(p3dt INTERFACE CGAL::CGAL)

# Threads (optional): p3dt::p3dt_parallel adds TBB through CGAL::TBB_support, which makes a
# data structure tagged CGAL::Parallel_tag usable, and with it the parallel range insertion.
find_package(TBB QUIET)
if(TBB_FOUND)
  include(CGAL_TBB_support)
  add_library(p3dt_parallel INTERFACE)
  add_library(p3dt::p3dt_parallel ALIAS p3dt_parallel)
  target_link_libraries(p3dt_parallel INTERFACE p3dt CGAL::TBB_support)
  message(STATUS "p3dt: TBB ${TBB_VERSION} found: p3dt::p3dt_parallel")
else()
  message(STATUS "p3dt: TBB not found (Debian: libtbb-dev): no p3dt::p3dt_parallel, no parallel tests")
endif()

# ---------------------------------------------------------------------------
# Sub-projects (each one is optional and may not exist yet).
# ---------------------------------------------------------------------------
if(P3DT_BUILD_TESTS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/test/CMakeLists.txt")
  enable_testing()
  add_subdirectory(test)
endif()

if(P3DT_BUILD_EXAMPLES AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt")
  add_subdirectory(examples)
endif()

if(P3DT_BUILD_BENCHMARKS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/benchmark/CMakeLists.txt")
  add_subdirectory(benchmark)
endif()

# ---------------------------------------------------------------------------
# Installation and CMake package files.
# ---------------------------------------------------------------------------
set(P3DT_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/p3dt")

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

install(TARGETS p3dt EXPORT p3dtTargets)

install(EXPORT p3dtTargets
  NAMESPACE p3dt::
  DESTINATION ${P3DT_INSTALL_CMAKEDIR})

configure_package_config_file(
  "${CMAKE_CURRENT_SOURCE_DIR}/cmake/p3dtConfig.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/p3dtConfig.cmake"
  INSTALL_DESTINATION ${P3DT_INSTALL_CMAKEDIR})

write_basic_package_version_file(
  "${CMAKE_CURRENT_BINARY_DIR}/p3dtConfigVersion.cmake"
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion
  ARCH_INDEPENDENT)

install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/p3dtConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/p3dtConfigVersion.cmake"
  DESTINATION ${P3DT_INSTALL_CMAKEDIR})

install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
