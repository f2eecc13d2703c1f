# Examples of p3dt. Each one is a single source file linked to the p3dt::p3dt target, the way
# a user project links it after find_package(p3dt).

add_executable(quickstart quickstart.cpp)
target_link_libraries(quickstart PRIVATE p3dt::p3dt)
target_compile_options(quickstart PRIVATE -Wall -Wextra)

# The quick-start demo doubles as a test: it exits non-zero when a triangulation is invalid,
# lacks a point, or its cells do not tile the torus. (Without enable_testing(), i.e. with
# P3DT_BUILD_TESTS=OFF, CMake ignores this line.)
add_test(NAME example_quickstart COMMAND quickstart)
