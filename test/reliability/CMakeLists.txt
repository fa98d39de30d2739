# Reliability: bad input, corrupt models, crash-safe saves, determinism.
shape_motif_add_gtest(test_reliability_input test_bad_input.cpp)
shape_motif_add_gtest(test_reliability_models test_models.cpp)

# The apps are run as child processes (exit codes, stderr, files written).
if(TARGET shape_motif_train AND TARGET shape_motif_classify AND TARGET shape_motif_synth)
  shape_motif_add_gtest(test_reliability_apps test_apps.cpp)
  shape_motif_test_apps(test_reliability_apps synth train classify eval deep)
  if(PCL_SHAPE_MOTIF_HAVE_DEEP)
    target_compile_definitions(test_reliability_apps PRIVATE PCL_SHAPE_MOTIF_HAVE_DEEP)
  endif()
endif()
