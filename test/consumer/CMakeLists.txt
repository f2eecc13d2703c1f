cmake_minimum_required(VERSION 3.20)

project(p3dt_consumer LANGUAGES CXX)

# Stand-alone project: consumes an installed p3dt through its package files.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(p3dt 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE p3dt::p3dt)
