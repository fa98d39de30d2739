# Evaluation toolkit: dataset loading, the paper's protocol (splits, metrics),
# the baselines, t-SNE and the JSON/HTML report.
find_package(nlohmann_json 3 REQUIRED)
target_sources(pcl_shape_motif PRIVATE
  dataset.cpp
  metrics.cpp
  method.cpp
  calibration.cpp
  global_descriptors.cpp
  description_baselines.cpp
  sac_primitives.cpp
  tsne.cpp
  report_json.cpp
  report_html.cpp)
target_link_libraries(pcl_shape_motif PRIVATE nlohmann_json::nlohmann_json)
