# Runs doc/examples/python/classify.py as a user would: it trains on a small
# synthetic dataset and labels two committed real objects.
set(work ${BUILD}/python_example_work)
file(REMOVE_RECURSE ${work})
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${BUILD}/python
  ${PYTHON} -c "import pcl_shape_motif as p; p.synthetic.generate('${work}/ds', seed=3, scans_per_category=4, instances_per_category=2)"
  RESULT_VARIABLE code)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "could not generate the example's dataset")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${BUILD}/python
  ${PYTHON} ${SOURCE}/doc/examples/python/classify.py ${work}/ds
  ${SOURCE}/test/data/mosd_objects/box/learn8_2.pcd ${SOURCE}/test/data/mosd_objects/can/learn34_2.pcd
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT code EQUAL 0 OR NOT out MATCHES "categories: amphora, ball, box, can, plate, sack, teddy" OR
   NOT out MATCHES "learn8_2.pcd: [a-z]+ \\(confidence")
  message(FATAL_ERROR "the example failed (exit ${code}):\n${out}\n${err}")
endif()
