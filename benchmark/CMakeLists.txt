# The benchmark: p3dt against CGAL's periodic and R^3 Delaunay triangulations.
# Built with the project's build type (Release, i.e. -O3 -DNDEBUG, by default).
#
#   cmake --preset default && cmake --build --preset default --target p3dt_benchmark
#   cd build/default && ./benchmark/p3dt_benchmark --help

add_executable(p3dt_benchmark p3dt_benchmark.cpp)
target_link_libraries(p3dt_benchmark PRIVATE p3dt::p3dt)
# With TBB, the threaded codes p3dt_parallel and cgal_dt3_parallel (--threads N).
if(TARGET p3dt::p3dt_parallel)
  target_link_libraries(p3dt_benchmark PRIVATE p3dt::p3dt_parallel)
endif()
target_compile_options(p3dt_benchmark PRIVATE -Wall -Wextra)

# What the report prints about the build: compiler, build type and the flags of this target.
set(P3DT_BENCH_CONFIG_FLAGS "")
foreach(config Release Debug RelWithDebInfo MinSizeRel)
  string(TOUPPER "${config}" config_upper)
  string(APPEND P3DT_BENCH_CONFIG_FLAGS "$<$<CONFIG:${config}>:${CMAKE_CXX_FLAGS_${config_upper}}>")
endforeach()
get_target_property(P3DT_BENCH_CGAL_OPTIONS CGAL::CGAL INTERFACE_COMPILE_OPTIONS)
if(NOT P3DT_BENCH_CGAL_OPTIONS)
  set(P3DT_BENCH_CGAL_OPTIONS "")
endif()
list(JOIN P3DT_BENCH_CGAL_OPTIONS " " P3DT_BENCH_CGAL_OPTIONS)
# The p3dt revision measured (at configure time): the git commit, "+ local changes" when
# include/ differs from it. P3DT_BENCH_REVISION=... overrides it (e.g. for a source export).
set(P3DT_BENCH_REVISION "" CACHE STRING "p3dt revision the benchmark report names (empty: ask git)")
set(P3DT_BENCH_REVISION_TEXT "${P3DT_BENCH_REVISION}")
if(NOT P3DT_BENCH_REVISION_TEXT)
  set(P3DT_BENCH_REVISION_TEXT "unknown")
  find_package(Git QUIET)
  if(GIT_FOUND)
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      OUTPUT_VARIABLE P3DT_BENCH_GIT_HEAD OUTPUT_STRIP_TRAILING_WHITESPACE
      RESULT_VARIABLE P3DT_BENCH_GIT_RESULT ERROR_QUIET)
    if(P3DT_BENCH_GIT_RESULT EQUAL 0)
      execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain -- include
        WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
        OUTPUT_VARIABLE P3DT_BENCH_GIT_DIRTY OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      set(P3DT_BENCH_REVISION_TEXT "${P3DT_BENCH_GIT_HEAD}")
      if(P3DT_BENCH_GIT_DIRTY)
        string(APPEND P3DT_BENCH_REVISION_TEXT " + local changes in include/")
      endif()
    endif()
  endif()
endif()

# Both benchmarks print these in their reports.
set(P3DT_BENCH_DEFINITIONS
  "P3DT_BENCH_REVISION=\"p3dt ${PROJECT_VERSION}, ${P3DT_BENCH_REVISION_TEXT}\""
  "P3DT_BENCH_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\""
  "P3DT_BENCH_BUILD_TYPE=\"$<CONFIG>\""
  "P3DT_BENCH_FLAGS=\"${CMAKE_CXX_FLAGS} ${P3DT_BENCH_CONFIG_FLAGS} -std=c++17 ${P3DT_BENCH_CGAL_OPTIONS}\"")
target_compile_definitions(p3dt_benchmark PRIVATE ${P3DT_BENCH_DEFINITIONS})

# Smoke test for CI: every mode at a tiny size; it must run and print its report. No speed
# assertion: it fails only if a run fails or the periodic codes disagree on the cell count.
add_test(NAME benchmark_smoke
  COMMAND p3dt_benchmark --sizes 1000 --repeats 1 --sets uniform,clustered,cosmo,box500
          --one-by-one --one-by-one-sizes 1000
          --small --small-sizes 1,10,100 --small-target-ms 5 --small-batches 2
          --csv ${CMAKE_CURRENT_BINARY_DIR}/benchmark_smoke.csv
          --markdown ${CMAKE_CURRENT_BINARY_DIR}/benchmark_smoke.md)
set_tests_properties(benchmark_smoke PROPERTIES TIMEOUT 600 LABELS benchmark)

# The time-step benchmark: bulk update (move_points) against a rebuild and CGAL's move_point.
#   ./benchmark/p3dt_timestep_benchmark --sizes 100000 --displacements 0.01,0.05,0.2,1
add_executable(p3dt_timestep_benchmark p3dt_timestep_benchmark.cpp)
target_link_libraries(p3dt_timestep_benchmark PRIVATE p3dt::p3dt)
target_compile_options(p3dt_timestep_benchmark PRIVATE -Wall -Wextra)
target_compile_definitions(p3dt_timestep_benchmark PRIVATE ${P3DT_BENCH_DEFINITIONS})
add_test(NAME timestep_benchmark_smoke
  COMMAND p3dt_timestep_benchmark --sizes 2000 --displacements 0.05,1 --check
          --csv ${CMAKE_CURRENT_BINARY_DIR}/timestep_benchmark_smoke.csv
          --markdown ${CMAKE_CURRENT_BINARY_DIR}/timestep_benchmark_smoke.md)
set_tests_properties(timestep_benchmark_smoke PROPERTIES TIMEOUT 600 LABELS benchmark)

# The engine's hot paths (range and one-by-one insertion, a time step, Voronoi volumes) on one
# uniform set, for comparing two versions of the headers side by side. Not built by default:
#   cmake --build build/default --target p3dt_engine_benchmark
#   ./benchmark/p3dt_engine_benchmark --n 1000000 --repeat 3 --displacement 0.05
add_executable(p3dt_engine_benchmark EXCLUDE_FROM_ALL p3dt_engine_benchmark.cpp)
target_link_libraries(p3dt_engine_benchmark PRIVATE p3dt::p3dt)
target_compile_options(p3dt_engine_benchmark PRIVATE -Wall -Wextra)

# The analysis functions (Voronoi volumes, DTFE densities and grid) on 1 and more threads,
# against the sequential class; needs TBB. Not built by default:
#   cmake --build build/default --target p3dt_analysis_benchmark
#   ./benchmark/p3dt_analysis_benchmark --n 1000000 --threads 1,2 --grid 128 --repeat 3
if(TARGET p3dt::p3dt_parallel)
  add_executable(p3dt_analysis_benchmark EXCLUDE_FROM_ALL p3dt_analysis_benchmark.cpp)
  target_link_libraries(p3dt_analysis_benchmark PRIVATE p3dt::p3dt p3dt::p3dt_parallel)
  target_compile_options(p3dt_analysis_benchmark PRIVATE -Wall -Wextra)
endif()
