find_package(nlohmann_json 3 REQUIRED)
shape_motif_add_gtest(test_evaluation
  test_evaluation_metrics.cpp
  test_evaluation_baselines.cpp
  test_dataset.cpp
  EVALUATION)
target_link_libraries(test_evaluation PRIVATE nlohmann_json::nlohmann_json)
# The app tests run the built app; skip (not fail) when apps are disabled.
shape_motif_test_apps(test_evaluation extract eval)
