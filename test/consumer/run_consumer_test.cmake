# Packaging check for p3dt, run by CTest as
#   cmake -DP3DT_BUILD_DIR=... -DWORK_DIR=... -DCONSUMER_SOURCE_DIR=... \
#         [-DP3DT_BUILD_CONFIG=...] [-DCONSUMER_*=...] -P run_consumer_test.cmake
#
# 1. install the p3dt build tree into a fresh prefix below WORK_DIR,
# 2. configure the consumer project against that prefix,
# 3. build it,
# 4. run it and require exit status 0.

cmake_minimum_required(VERSION 3.20)

foreach(var IN ITEMS P3DT_BUILD_DIR WORK_DIR CONSUMER_SOURCE_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer_test.cmake: ${var} must be set with -D")
  endif()
endforeach()

set(prefix    "${WORK_DIR}/prefix")
set(build_dir "${WORK_DIR}/build")

# Start from scratch every time so that stale files cannot hide a problem.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# Run a command, echo it, and stop with FATAL_ERROR when it does not succeed.
function(p3dt_run_step step)
  string(REPLACE ";" " " pretty "${ARGN}")
  message(STATUS "[consumer_package] ${step}: ${pretty}")
  execute_process(COMMAND ${ARGN}
    RESULT_VARIABLE rc
    OUTPUT_VARIABLE out
    ERROR_VARIABLE  out)
  if(NOT rc STREQUAL "0")
    message(FATAL_ERROR
      "[consumer_package] step '${step}' failed (result: ${rc})\n"
      "command: ${pretty}\n"
      "output:\n${out}")
  endif()
  message(STATUS "[consumer_package] ${step}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

# --- (a) install ------------------------------------------------------------
set(install_cmd "${CMAKE_COMMAND}" --install "${P3DT_BUILD_DIR}" --prefix "${prefix}")
if(DEFINED P3DT_BUILD_CONFIG AND NOT P3DT_BUILD_CONFIG STREQUAL "")
  list(APPEND install_cmd --config "${P3DT_BUILD_CONFIG}")
endif()
p3dt_run_step(install ${install_cmd})

foreach(f IN ITEMS p3dtConfig.cmake p3dtConfigVersion.cmake p3dtTargets.cmake)
  file(GLOB_RECURSE found "${prefix}/*/${f}")
  if(NOT found)
    message(FATAL_ERROR "[consumer_package] ${f} was not installed below ${prefix}")
  endif()
endforeach()

# --- (b) configure ----------------------------------------------------------
set(configure_cmd "${CMAKE_COMMAND}"
  -S "${CONSUMER_SOURCE_DIR}"
  -B "${build_dir}"
  "-DCMAKE_PREFIX_PATH=${prefix}"
  -DCMAKE_BUILD_TYPE=Release)
if(DEFINED CONSUMER_GENERATOR AND NOT CONSUMER_GENERATOR STREQUAL "")
  list(APPEND configure_cmd -G "${CONSUMER_GENERATOR}")
endif()
if(DEFINED CONSUMER_GENERATOR_PLATFORM AND NOT CONSUMER_GENERATOR_PLATFORM STREQUAL "")
  list(APPEND configure_cmd -A "${CONSUMER_GENERATOR_PLATFORM}")
endif()
if(DEFINED CONSUMER_GENERATOR_TOOLSET AND NOT CONSUMER_GENERATOR_TOOLSET STREQUAL "")
  list(APPEND configure_cmd -T "${CONSUMER_GENERATOR_TOOLSET}")
endif()
if(DEFINED CONSUMER_MAKE_PROGRAM AND NOT CONSUMER_MAKE_PROGRAM STREQUAL "")
  list(APPEND configure_cmd "-DCMAKE_MAKE_PROGRAM=${CONSUMER_MAKE_PROGRAM}")
endif()
if(DEFINED CONSUMER_CXX_COMPILER AND NOT CONSUMER_CXX_COMPILER STREQUAL "")
  list(APPEND configure_cmd "-DCMAKE_CXX_COMPILER=${CONSUMER_CXX_COMPILER}")
endif()
if(DEFINED CONSUMER_CXX_FLAGS AND NOT CONSUMER_CXX_FLAGS STREQUAL "")
  list(APPEND configure_cmd "-DCMAKE_CXX_FLAGS=${CONSUMER_CXX_FLAGS}")
endif()
if(DEFINED CONSUMER_CGAL_DIR AND NOT CONSUMER_CGAL_DIR STREQUAL "")
  list(APPEND configure_cmd "-DCGAL_DIR=${CONSUMER_CGAL_DIR}")
endif()
p3dt_run_step(configure ${configure_cmd})

# --- (c) build --------------------------------------------------------------
p3dt_run_step(build "${CMAKE_COMMAND}" --build "${build_dir}" --config Release)

# --- (d) run ----------------------------------------------------------------
set(exe_candidates
  "${build_dir}/consumer"
  "${build_dir}/consumer.exe"
  "${build_dir}/Release/consumer"
  "${build_dir}/Release/consumer.exe")
set(exe "")
foreach(c IN LISTS exe_candidates)
  if(EXISTS "${c}" AND NOT IS_DIRECTORY "${c}")
    set(exe "${c}")
    break()
  endif()
endforeach()
if(exe STREQUAL "")
  message(FATAL_ERROR "[consumer_package] consumer executable not found in ${build_dir}")
endif()

p3dt_run_step(run "${exe}")
message(STATUS "[consumer_package] consumer output:\n${step_output}")

# The threaded consumer (component "parallel"), built when the prefix's p3dt found TBB; the
# test requires it when this build tree has p3dt::p3dt_parallel.
get_filename_component(exe_dir "${exe}" DIRECTORY)
if(EXISTS "${exe_dir}/consumer_parallel")
  p3dt_run_step(run_parallel "${exe_dir}/consumer_parallel")
  message(STATUS "[consumer_package] consumer_parallel output:\n${step_output}")
elseif(P3DT_EXPECT_PARALLEL)
  message(FATAL_ERROR "[consumer_package] consumer_parallel was not built, though TBB was found")
endif()
message(STATUS "[consumer_package] passed")
