fayin_add_test(deform_tests
  SOURCES test_heads.cpp sibson_weights_test.cpp deform_properties_test.cpp articulation_test.cpp weights_cache_test.cpp palate_contact_test.cpp
  LIBS fayin_deform fayin_mesh fayin_pipeline fayin_store fayin_mesh_testing)
