# Examples of p3dt. Each one is a single source file linked to the p3dt::p3dt target, the way
# a user project links it after find_package(p3dt).

add_executable(quickstart quickstart.cpp)
target_link_libraries(quickstart PRIVATE p3dt::p3dt)
target_compile_options(quickstart PRIVATE -Wall -Wextra)

# The quick-start demo doubles as a test: it exits non-zero when a triangulation is invalid,
# lacks a point, or its cells do not tile the torus. (Without enable_testing(), i.e. with
# P3DT_BUILD_TESTS=OFF, CMake ignores this line.)
add_test(NAME example_quickstart COMMAND quickstart)

# The analysis examples: DTFE densities of a cosmological particle set, and Voronoi volumes of
# a particle table. libpng (Debian libpng-dev) gives dtfe_density its PNG slice and HDF5
# (libhdf5-dev) its HDF5 reader; both are optional.
find_package(PNG QUIET)
# HDF5 through pkg-config: CMake's FindHDF5 needs the C language, which this project does not
# enable. Debian's libhdf5-dev installs hdf5.pc.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(P3DT_HDF5 QUIET IMPORTED_TARGET hdf5)
endif()

add_executable(dtfe_density dtfe_density.cpp)
target_link_libraries(dtfe_density PRIVATE p3dt::p3dt)
target_compile_options(dtfe_density PRIVATE -Wall -Wextra)
if(PNG_FOUND)
  target_link_libraries(dtfe_density PRIVATE PNG::PNG)
  target_compile_definitions(dtfe_density PRIVATE P3DT_EXAMPLES_HAVE_PNG)
else()
  message(STATUS "p3dt: libpng not found: dtfe_density writes no PNG slice")
endif()
if(P3DT_HDF5_FOUND)
  target_link_libraries(dtfe_density PRIVATE PkgConfig::P3DT_HDF5)
  target_compile_definitions(dtfe_density PRIVATE P3DT_EXAMPLES_HAVE_HDF5)
else()
  message(STATUS "p3dt: HDF5 not found: dtfe_density reads no HDF5 snapshots")
endif()

add_executable(voronoi_volumes voronoi_volumes.cpp)
target_link_libraries(voronoi_volumes PRIVATE p3dt::p3dt)
target_compile_options(voronoi_volumes PRIVATE -Wall -Wextra)

# A run of time steps: the particles on their Zel'dovich trajectories, one move_points() a step
# on cells sorted once in memory; each step is compared with a rebuild.
add_executable(time_steps time_steps.cpp)
target_link_libraries(time_steps PRIVATE p3dt::p3dt)
target_compile_options(time_steps PRIVATE -Wall -Wextra)

# With TBB, the analysis examples triangulate and compute on several threads (--threads N,
# examples/threads.h).
if(TARGET p3dt::p3dt_parallel)
  foreach(example dtfe_density voronoi_volumes time_steps)
    target_link_libraries(${example} PRIVATE p3dt::p3dt_parallel)
  endforeach()
endif()

# Small runs as tests: each exits non-zero when a check (volume sums, mass conservation, a time
# step against its rebuild) or a reader round trip fails.
add_test(NAME example_dtfe_density
  COMMAND dtfe_density --particles 16 --grid 8 --pixels 64 --out ${CMAKE_CURRENT_BINARY_DIR}/dtfe_density_test)
add_test(NAME example_dtfe_density_readers COMMAND dtfe_density --self-test)
add_test(NAME example_time_steps COMMAND time_steps --particles 16 --steps 4)
add_test(NAME example_voronoi_volumes_fcc
  COMMAND voronoi_volumes --fcc 3 --box 3 --threads 1 --out ${CMAKE_CURRENT_BINARY_DIR}/voronoi_volumes_fcc.txt)
add_test(NAME example_voronoi_volumes_random
  COMMAND voronoi_volumes --points 2000 --out ${CMAKE_CURRENT_BINARY_DIR}/voronoi_volumes_random.txt)
# Options are checked before any work: an unknown one or a number out of range is an error
# that names it (the programs exit with status 2).
add_test(NAME example_options_unknown COMMAND voronoi_volumes --txt particles.txt)
set_tests_properties(example_options_unknown PROPERTIES PASS_REGULAR_EXPRESSION "unknown argument '--txt'")
add_test(NAME example_options_range COMMAND dtfe_density --grid 0)
set_tests_properties(example_options_range PROPERTIES PASS_REGULAR_EXPRESSION "option --grid must lie in \\[1, 4096\\], got 0")
add_test(NAME example_options_count COMMAND voronoi_volumes --points -1)
set_tests_properties(example_options_count PROPERTIES PASS_REGULAR_EXPRESSION "option --points must lie in \\[1, 1e\\+09\\], got -1")
