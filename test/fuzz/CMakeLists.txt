# libFuzzer targets of p3dt: fuzz_insert and fuzz_stream (see README.md beside this file).
#
# Not part of the default build: configure this directory on its own, with clang, and
# P3DT_BUILD_FUZZERS=ON:
#
#   cmake -S test/fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DP3DT_BUILD_FUZZERS=ON
#   cmake --build build/fuzz -j1
#
# It also works under add_subdirectory() from a parent project that defines p3dt::p3dt.
cmake_minimum_required(VERSION 3.20)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(p3dt_fuzz LANGUAGES CXX)
  # Optimised, with debug information; NDEBUG like a user's release build unless
  # P3DT_FUZZ_WITH_ASSERTIONS is ON. Set before find_package(CGAL), which picks its own default.
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
  endif()
endif()

option(P3DT_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(P3DT_FUZZ_WITH_ASSERTIONS "Keep CGAL's assertions and preconditions (no NDEBUG)" OFF)

if(NOT P3DT_BUILD_FUZZERS)
  message(STATUS "p3dt fuzz: P3DT_BUILD_FUZZERS is OFF, not building the fuzzers")
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "p3dt fuzz: libFuzzer needs clang (the compiler is ${CMAKE_CXX_COMPILER_ID}); "
                  "not building the fuzzers. Configure with -DCMAKE_CXX_COMPILER=clang++.")
  return()
endif()

find_package(CGAL REQUIRED)

get_filename_component(P3DT_FUZZ_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
# The library headers to fuzz: this checkout's by default. Point it to a scratch copy to fuzz
# past a known bug with a candidate fix applied (see README.md).
set(P3DT_FUZZ_INCLUDE_DIR "${P3DT_FUZZ_ROOT}/include" CACHE PATH "p3dt headers the fuzzers are built against")
set(P3DT_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

foreach(fuzzer fuzz_insert fuzz_stream)
  add_executable(${fuzzer} ${fuzzer}.cpp)
  if(TARGET p3dt::p3dt AND P3DT_FUZZ_INCLUDE_DIR STREQUAL "${P3DT_FUZZ_ROOT}/include")
    target_link_libraries(${fuzzer} PRIVATE p3dt::p3dt)
  else()
    target_include_directories(${fuzzer} PRIVATE "${P3DT_FUZZ_INCLUDE_DIR}")
    target_link_libraries(${fuzzer} PRIVATE CGAL::CGAL)
  endif()
  # "support/oracle.h" and "fuzz_common.h".
  target_include_directories(${fuzzer} PRIVATE "${P3DT_FUZZ_ROOT}/test" "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_features(${fuzzer} PRIVATE cxx_std_17)
  target_compile_options(${fuzzer} PRIVATE ${P3DT_FUZZ_FLAGS} -Wall -Wextra)
  target_link_options(${fuzzer} PRIVATE ${P3DT_FUZZ_FLAGS})
  if(P3DT_FUZZ_WITH_ASSERTIONS)
    target_compile_options(${fuzzer} PRIVATE -UNDEBUG)
  endif()
endforeach()
