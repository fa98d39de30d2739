# The Python module with python3 -m pytest (Debian's python3-pytest).
if(TARGET pcl_shape_motif_python)
  add_test(NAME python_module
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_pcl_shape_motif.py)
  set_tests_properties(python_module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PCL_SHAPE_MOTIF_TEST_FIXTURE=${PROJECT_SOURCE_DIR}/test/data/mosd_objects;PCL_SHAPE_MOTIF_APPS=${PROJECT_BINARY_DIR}/apps"
    COST 200)
  # The README's Python example on the committed real fixture, with a small
  # synthetic dataset the example trains on.
  add_test(NAME python_example
    COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE} -DBUILD=${PROJECT_BINARY_DIR}
            -DSOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_example.cmake)
endif()
