cmake_minimum_required(VERSION 3.20)

project(p3dt_consumer LANGUAGES CXX)

# Stand-alone project: consumes an installed p3dt through its package files.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(p3dt 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE p3dt::p3dt)

# The threaded consumer: the component "parallel" when TBB is installed (it is in CI).
find_package(p3dt 0.1 COMPONENTS parallel)
if(p3dt_parallel_FOUND)
  add_executable(consumer_parallel main.cpp)
  target_compile_definitions(consumer_parallel PRIVATE P3DT_CONSUMER_PARALLEL)
  target_link_libraries(consumer_parallel PRIVATE p3dt::p3dt_parallel)
endif()
