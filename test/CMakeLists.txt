find_package(GTest REQUIRED)
# adversarial.cpp runs queries from several std::threads (GTest brings Threads along too, but
# the tests should not depend on that).
find_package(Threads REQUIRED)
include(GoogleTest)

# ---------------------------------------------------------------------------
# Unit tests: every test/*.cpp goes into one executable.  The sources are
# written in parallel with this file, so an empty glob is not an error.
# ---------------------------------------------------------------------------
file(GLOB P3DT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# A sanitizer build that needs only some of the tests (the tsan preset: adversarial.cpp) can
# build p3dt_tests from those files alone: a list of file names in test/, empty for all.
set(P3DT_TEST_ONLY "" CACHE STRING "test/*.cpp files to build into p3dt_tests, e.g. adversarial.cpp (empty: all)")
if(P3DT_TEST_ONLY)
  set(P3DT_TEST_SOURCES "")
  foreach(name IN LISTS P3DT_TEST_ONLY)
    if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${name}")
      message(FATAL_ERROR "p3dt: P3DT_TEST_ONLY names ${name}, which is not in ${CMAKE_CURRENT_SOURCE_DIR}")
    endif()
    list(APPEND P3DT_TEST_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/${name}")
  endforeach()
  message(STATUS "p3dt: p3dt_tests built from ${P3DT_TEST_ONLY} only (P3DT_TEST_ONLY)")
endif()

if(P3DT_TEST_SOURCES)
  add_executable(p3dt_tests ${P3DT_TEST_SOURCES})
  target_link_libraries(p3dt_tests PRIVATE p3dt::p3dt GTest::gtest_main Threads::Threads)
  # With TBB, the tests of the parallel insertion (test/parallel_insertion.cpp) are built too.
  if(TARGET p3dt::p3dt_parallel)
    target_link_libraries(p3dt_tests PRIVATE p3dt::p3dt_parallel)
  endif()
  # Lets tests write #include "support/oracle.h".
  target_include_directories(p3dt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(p3dt_tests PRIVATE -Wall -Wextra)
  gtest_discover_tests(p3dt_tests DISCOVERY_TIMEOUT 120)
  # A unity build: the test files joined into P3DT_TEST_UNITY_JOBS translation units, one per
  # build job. Each file keeps its names in a namespace of its own, so they join cleanly, and
  # the CGAL and p3dt templates they share are parsed and instantiated once per unit instead
  # of once per file. 0 builds one unit per file (quicker to rebuild after editing one test).
  set(P3DT_TEST_UNITY_JOBS "0" CACHE STRING "Translation units to join the test files into (0: one per file)")
  list(LENGTH P3DT_TEST_SOURCES p3dt_test_count)
  if(P3DT_TEST_UNITY_JOBS GREATER 0 AND p3dt_test_count GREATER 1)
    math(EXPR p3dt_batch "(${p3dt_test_count} + ${P3DT_TEST_UNITY_JOBS} - 1) / ${P3DT_TEST_UNITY_JOBS}")
    set_target_properties(p3dt_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${p3dt_batch})
    message(STATUS "p3dt: p3dt_tests as a unity build, ${P3DT_TEST_UNITY_JOBS} units of up to ${p3dt_batch} files")
  endif()
else()
  message(STATUS "p3dt: no test/*.cpp sources found, not building p3dt_tests")
endif()

# ---------------------------------------------------------------------------
# The .vtu output read back by an independent reader, meshio (PyPI): registered only when the
# Python found here imports meshio and numpy (an activated virtual environment is found first;
# or pass -DPython3_EXECUTABLE=...). The first test writes the files, the second reads them.
# ---------------------------------------------------------------------------
find_package(Python3 COMPONENTS Interpreter QUIET)
if(TARGET p3dt_tests AND Python3_Interpreter_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import meshio, numpy"
    RESULT_VARIABLE P3DT_MESHIO_STATUS OUTPUT_QUIET ERROR_QUIET)
  if(P3DT_MESHIO_STATUS EQUAL 0)
    set(P3DT_VTK_REFERENCE_DIR "${CMAKE_CURRENT_BINARY_DIR}/vtk_reference")
    add_test(NAME vtu_write_reference
      COMMAND ${CMAKE_COMMAND} -E env "P3DT_VTK_OUTPUT_DIR=${P3DT_VTK_REFERENCE_DIR}"
        $<TARGET_FILE:p3dt_tests> --gtest_filter=VtkWriter.ReferenceFilesForAnIndependentReader)
    set_tests_properties(vtu_write_reference PROPERTIES FIXTURES_SETUP vtu_reference)
    add_test(NAME vtu_meshio_readback
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_vtu_meshio.py ${P3DT_VTK_REFERENCE_DIR})
    set_tests_properties(vtu_meshio_readback PROPERTIES FIXTURES_REQUIRED vtu_reference)
  else()
    message(STATUS "p3dt: ${Python3_EXECUTABLE} cannot import meshio: no vtu_meshio_readback test")
  endif()
endif()

# ---------------------------------------------------------------------------
# Build variants (test/build_variants): the same triangulations with the default flags,
# -O3 -march=native and -ffp-contract=fast (FMA). Three more CGAL translation units.
# ---------------------------------------------------------------------------
option(P3DT_BUILD_VARIANT_TESTS "Build the digest program three times (default, -march=native, FMA) and compare" ON)
if(P3DT_BUILD_VARIANT_TESTS)
  add_subdirectory(build_variants)
endif()

# ---------------------------------------------------------------------------
# Packaging test: install this build tree into a scratch prefix, then build
# and run a separate project that consumes it through find_package(p3dt).
# ---------------------------------------------------------------------------
set(P3DT_CONSUMER_WORK_DIR "${CMAKE_CURRENT_BINARY_DIR}/consumer_package")

add_test(NAME consumer_package
  COMMAND ${CMAKE_COMMAND}
    "-DP3DT_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "-DP3DT_BUILD_CONFIG=$<CONFIG>"
    "-DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer"
    "-DWORK_DIR=${P3DT_CONSUMER_WORK_DIR}"
    "-DCONSUMER_GENERATOR=${CMAKE_GENERATOR}"
    "-DCONSUMER_GENERATOR_PLATFORM=${CMAKE_GENERATOR_PLATFORM}"
    "-DCONSUMER_GENERATOR_TOOLSET=${CMAKE_GENERATOR_TOOLSET}"
    "-DCONSUMER_MAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
    "-DCONSUMER_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DCONSUMER_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DCONSUMER_CGAL_DIR=${CGAL_DIR}"
    "-DP3DT_EXPECT_PARALLEL=$<BOOL:${TBB_FOUND}>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(consumer_package PROPERTIES
  TIMEOUT 900
  LABELS packaging)
