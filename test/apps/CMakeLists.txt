# End-to-end tests of the shape_motif_scene app. They run the built apps
# (synth + train build a tiny model once into this build folder).
if(TARGET shape_motif_scene AND TARGET shape_motif_synth AND TARGET shape_motif_train)
  find_package(nlohmann_json 3 REQUIRED)
  shape_motif_add_gtest(test_scene_app test_scene_app.cpp)
  target_link_libraries(test_scene_app PRIVATE nlohmann_json::nlohmann_json)
  shape_motif_test_apps(test_scene_app scene synth train)
  target_compile_definitions(test_scene_app PRIVATE
    SHAPE_MOTIF_SCENE_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/scene_app_work")
endif()

# The train / classify / merge / eval apps end to end.
if(TARGET shape_motif_synth AND TARGET shape_motif_train AND TARGET shape_motif_classify
   AND TARGET shape_motif_merge AND TARGET shape_motif_eval AND TARGET shape_motif_gap)
  find_package(nlohmann_json 3 REQUIRED)
  shape_motif_add_gtest(test_pipeline_apps test_pipeline_apps.cpp)
  target_link_libraries(test_pipeline_apps PRIVATE nlohmann_json::nlohmann_json)
  shape_motif_test_apps(test_pipeline_apps synth train classify merge eval gap)
  target_compile_definitions(test_pipeline_apps PRIVATE
    SHAPE_MOTIF_PIPELINE_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/pipeline_apps_work")
endif()

# The halves and the learning order of shape_motif_eval --incremental-curve.
if(TARGET shape_motif_apps_eval)
  shape_motif_add_gtest(test_incremental_curve test_incremental_curve.cpp)
  target_link_libraries(test_incremental_curve PRIVATE shape_motif_apps_eval)
endif()

# The ensemble beats every single hierarchy on the default synthetic dataset
# (the paper's claim; ~4 min: the whole default evaluation of shape_motif).
if(TARGET shape_motif_synth AND TARGET shape_motif_eval)
  find_package(nlohmann_json 3 REQUIRED)
  shape_motif_add_gtest(test_default_eval test_default_eval.cpp COST 1000)
  target_link_libraries(test_default_eval PRIVATE nlohmann_json::nlohmann_json)
  shape_motif_test_apps(test_default_eval synth eval)
  target_compile_definitions(test_default_eval PRIVATE
    SHAPE_MOTIF_DEFAULT_EVAL_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/default_eval_work"
    SHAPE_MOTIF_REAL_FIXTURE="${PROJECT_SOURCE_DIR}/test/data/mosd_objects")
endif()
