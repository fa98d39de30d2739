# Installs the current build into a staging prefix, then configures, builds and
# runs the consumer project against it (cmake -P script, run by CTest).
# Then builds the README's example (doc/examples/classify_object) against the
# installed package, with CMake and with pkg-config, and runs it on a committed
# real object with a small model trained by the installed apps.
# Inputs: BUILD_DIR (this package's build), SOURCE_DIR (test/find_package),
# EXAMPLE_DIR (doc/examples/classify_object), OBJECT (a committed PCD), WORK_DIR.
foreach(var BUILD_DIR SOURCE_DIR EXAMPLE_DIR OBJECT WORK_DIR)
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

# The installed headers are API only: nothing of namespace internal, no file utility.
file(GLOB_RECURSE installed_headers "${prefix}/include/pcl_shape_motif/*")
foreach(header IN LISTS installed_headers)
  file(READ "${header}" text)
  if(text MATCHES "internal::|namespace internal")
    message(FATAL_ERROR "installed header ${header} carries namespace internal")
  endif()
endforeach()
if(EXISTS "${prefix}/include/pcl_shape_motif/atomic_file.h")
  message(FATAL_ERROR "the file utility atomic_file.h is installed")
endif()
message(STATUS "installed headers without internals: ok")

# What the installed package carries besides code: licence, docs, example, pkg-config.
include(GNUInstallDirs)
foreach(f "${CMAKE_INSTALL_DATAROOTDIR}/doc/pcl_shape_motif/LICENSE"
          "${CMAKE_INSTALL_DATAROOTDIR}/doc/pcl_shape_motif/README.md"
          "${CMAKE_INSTALL_DATAROOTDIR}/doc/pcl_shape_motif/examples/classify_object/main.cpp"
          "${CMAKE_INSTALL_DATAROOTDIR}/doc/pcl_shape_motif/examples/classify_object/CMakeLists.txt"
          "${CMAKE_INSTALL_LIBDIR}/pkgconfig/pcl_shape_motif.pc")
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
message(STATUS "licence, docs, example and pkg-config file installed: ok")

# A small model from the installed apps: three categories, a few scans each.
run("generate example data" "${prefix}/bin/shape_motif_synth" --out "${WORK_DIR}/data" --categories box,can,ball
    --scans-per-category 8 --instances-per-category 4 --threads 2)
run("train example model" "${prefix}/bin/shape_motif_train" --dataset "${WORK_DIR}/data" --model "${WORK_DIR}/example.smh"
    --threads 2)

# The example as the README builds it: CMake against the installed package.
run("configure example" ${CMAKE_COMMAND} -S "${EXAMPLE_DIR}" -B "${WORK_DIR}/example"
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}")
run("build example" ${CMAKE_COMMAND} --build "${WORK_DIR}/example")
function(expect_label step)
  execute_process(COMMAND ${ARGN} "${WORK_DIR}/example.smh" "${OBJECT}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "^label (box|can|ball|unknown), confidence [0-9.e-]+\n  ball [0-9.e-]+\n  box [0-9.e-]+\n  can [0-9.e-]+\n$")
    message(FATAL_ERROR "${step}: no label and responses (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${step}: ok: ${out}")
endfunction()
expect_label("run example" "${WORK_DIR}/example/classify_object")

# The same source with pkg-config alone, no CMake.
find_program(PKG_CONFIG pkg-config)
find_program(CXX_COMPILER NAMES c++ g++)
if(PKG_CONFIG AND CXX_COMPILER)
  set(ENV{PKG_CONFIG_PATH} "${prefix}/${CMAKE_INSTALL_LIBDIR}/pkgconfig")
  execute_process(COMMAND "${PKG_CONFIG}" --cflags --libs pcl_shape_motif
                  RESULT_VARIABLE rc OUTPUT_VARIABLE flags ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config --cflags --libs pcl_shape_motif failed (${rc}): ${err}")
  endif()
  separate_arguments(flags UNIX_COMMAND "${flags}")
  run("build example with pkg-config" "${CXX_COMPILER}" -std=c++17 -O1 "${EXAMPLE_DIR}/main.cpp"
      -o "${WORK_DIR}/classify_object_pc" ${flags})
  expect_label("run pkg-config example" "${WORK_DIR}/classify_object_pc")
else()
  message(STATUS "pkg-config or a C++ compiler not found: the pkg-config build is not checked")
endif()
