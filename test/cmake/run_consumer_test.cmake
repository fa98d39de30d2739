# Installs the current build into a staging prefix, then configures, builds and
# runs the consumer project against it (cmake -P script, run by CTest).
# Inputs: BUILD_DIR (this package's build), SOURCE_DIR (test/find_package), WORK_DIR.
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_consumer_test.cmake: ${var} is not set")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/stage")

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${step}: ok")
endfunction()

run("install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
if(NOT EXISTS "${prefix}/include/pcl_shape_motif/export.h")
  message(FATAL_ERROR "export.h was not installed")
endif()
run("configure consumer" ${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/build"
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}")
run("build consumer" ${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("run consumer" "${WORK_DIR}/build/consumer")
run("run templates consumer" "${WORK_DIR}/build/consumer_templates")
run("run synthetic consumer" "${WORK_DIR}/build/consumer_synthetic")
# Linking the core pulls in neither component.
execute_process(COMMAND readelf -d "${WORK_DIR}/build/consumer" OUTPUT_VARIABLE needed RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT needed MATCHES "libpcl_shape_motif\\.so")
  message(FATAL_ERROR "readelf failed on the consumer or it does not need libpcl_shape_motif.so:\n${needed}")
endif()
if(needed MATCHES "pcl_shape_motif_(synthetic|evaluation)")
  message(FATAL_ERROR "the core consumer needs a component library:\n${needed}")
endif()
message(STATUS "core consumer needs no component: ok")
# An unknown component fails find_package with a message naming it.
file(WRITE "${WORK_DIR}/bad/CMakeLists.txt" "cmake_minimum_required(VERSION 3.16)\nproject(bad C CXX)\nfind_package(pcl_shape_motif REQUIRED COMPONENTS reports)\n")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${WORK_DIR}/bad" -B "${WORK_DIR}/bad/build" "-DCMAKE_PREFIX_PATH=${prefix}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "reports")
  message(FATAL_ERROR "find_package with an unknown component did not fail naming it (${rc}):\n${out}\n${err}")
endif()
message(STATUS "unknown component refused: ok")
# An installed app starts from the staging prefix without LD_LIBRARY_PATH.
run("run installed app" ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH "${prefix}/bin/shape_motif_synth" --help)
