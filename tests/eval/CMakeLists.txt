# core/eval: metrics, JSONL results (resume, merge), summary tables, inputs and the batch driver.
prismcad_add_test(test_eval_metrics SOURCES test_metrics.cpp LIBS pc_eval pc_mesh pc_voxel)
prismcad_add_test(test_eval_results SOURCES test_results.cpp LIBS pc_eval)
prismcad_add_test(test_eval_inputs SOURCES test_inputs.cpp LIBS pc_eval pc_voxel)
