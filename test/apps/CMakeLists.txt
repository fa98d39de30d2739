# End-to-end tests of the shape_motif_scene app. They run the built apps
# (synth + train build a tiny model once into this build folder).
if(TARGET shape_motif_scene AND TARGET shape_motif_synth AND TARGET shape_motif_train)
  find_package(nlohmann_json 3 REQUIRED)
  shape_motif_add_gtest(test_scene_app test_scene_app.cpp)
  target_link_libraries(test_scene_app PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(test_scene_app PRIVATE
    SHAPE_MOTIF_SCENE_APP="$<TARGET_FILE:shape_motif_scene>"
    SHAPE_MOTIF_SYNTH_APP="$<TARGET_FILE:shape_motif_synth>"
    SHAPE_MOTIF_TRAIN_APP="$<TARGET_FILE:shape_motif_train>"
    SHAPE_MOTIF_SCENE_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/scene_app_work")
  add_dependencies(test_scene_app shape_motif_scene shape_motif_synth shape_motif_train)
endif()

# The train / classify / merge / eval apps end to end.
if(TARGET shape_motif_synth AND TARGET shape_motif_train AND TARGET shape_motif_classify
   AND TARGET shape_motif_merge AND TARGET shape_motif_eval AND TARGET shape_motif_gap)
  find_package(nlohmann_json 3 REQUIRED)
  shape_motif_add_gtest(test_pipeline_apps test_pipeline_apps.cpp)
  target_link_libraries(test_pipeline_apps PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(test_pipeline_apps PRIVATE
    SYNTH="$<TARGET_FILE:shape_motif_synth>" TRAIN="$<TARGET_FILE:shape_motif_train>"
    CLASSIFY="$<TARGET_FILE:shape_motif_classify>" MERGE="$<TARGET_FILE:shape_motif_merge>"
    EVAL="$<TARGET_FILE:shape_motif_eval>" GAP="$<TARGET_FILE:shape_motif_gap>"
    SHAPE_MOTIF_PIPELINE_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/pipeline_apps_work")
  add_dependencies(test_pipeline_apps shape_motif_synth shape_motif_train shape_motif_classify
    shape_motif_merge shape_motif_eval shape_motif_gap)
endif()

# The ensemble beats every single hierarchy on the default synthetic dataset
# (the paper's claim; ~2 min: the whole default evaluation of shape_motif).
if(TARGET shape_motif_synth AND TARGET shape_motif_eval)
  find_package(nlohmann_json 3 REQUIRED)
  shape_motif_add_gtest(test_default_eval test_default_eval.cpp)
  target_link_libraries(test_default_eval PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(test_default_eval PRIVATE
    SYNTH="$<TARGET_FILE:shape_motif_synth>" EVAL="$<TARGET_FILE:shape_motif_eval>"
    SHAPE_MOTIF_DEFAULT_EVAL_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/default_eval_work"
    SHAPE_MOTIF_REAL_FIXTURE="${PROJECT_SOURCE_DIR}/test/data/mosd_objects")
  add_dependencies(test_default_eval shape_motif_synth shape_motif_eval)
endif()
