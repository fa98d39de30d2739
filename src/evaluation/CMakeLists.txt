# Component pcl_shape_motif::evaluation: the paper's protocol (splits, metrics),
# the baselines, calibration and rejection, t-SNE and the JSON/HTML report.
find_package(nlohmann_json 3 REQUIRED)
shape_motif_add_component(evaluation
  metrics.cpp
  method.cpp
  calibration.cpp
  global_descriptors.cpp
  description_baselines.cpp
  sac_primitives.cpp
  tsne.cpp
  report_json.cpp
  report_html.cpp
  scene_score.cpp)
target_link_libraries(pcl_shape_motif_evaluation PRIVATE nlohmann_json::nlohmann_json)
