# core/eval: metrics, JSONL results (resume, merge), summary tables, inputs and the batch driver.
prismcad_add_test(test_eval_metrics SOURCES test_metrics.cpp LIBS pc_eval pc_mesh pc_voxel)
prismcad_add_test(test_eval_results SOURCES test_results.cpp LIBS pc_eval)
prismcad_add_test(test_eval_inputs SOURCES test_inputs.cpp LIBS pc_eval pc_voxel)
prismcad_add_test(test_eval_rotation SOURCES test_eval_rotation.cpp LIBS pc_eval pc_voxel)
# Exact IoU, CD, IR and failure causes, the vanishing / rounded-away messages, content labels, frames.
prismcad_add_test(test_eval_comparable SOURCES test_eval_comparable.cpp LIBS pc_eval pc_voxel nlohmann_json::nlohmann_json)
# Scoring with real solids (pc_eval_job links pc_infer, hence LibTorch).
if(TARGET pc_eval_job)
  prismcad_add_test(test_eval_job SOURCES test_eval_job.cpp LIBS pc_eval_job pc_cad pc_model pc_sketch)
  # Exact IoU and CD against a solid ground truth in its own frame, failure causes, timeout.
  prismcad_add_test(test_eval_exact_job SOURCES test_eval_exact_job.cpp
    LIBS pc_eval_job pc_cad pc_model pc_sketch nlohmann_json::nlohmann_json)
  # Batch fault injection with CAD JSON whose OCCT Booleans leave no solid; kill (a forked child) and resume.
  # The design-intent score on hand-made DeepCAD fixtures with known scores (issue 19).
  prismcad_add_test(test_intent_score SOURCES test_intent_score.cpp LIBS pc_eval_job pc_cad pc_model pc_sketch)
  prismcad_add_test(test_eval_batch_faults SOURCES test_eval_batch_faults.cpp LIBS pc_eval_job pc_cad pc_voxel)
endif()
# A measurement tool, not a test (not run by ctest): exact IoU without and with the fine refinement
# (core/infer/fine_refine.h) on inputs with a solid ground truth, the fine input voxelized from it.
# Built on request: ninja -C build fine_refine_dev.
if(TARGET pc_eval_job)
  add_executable(fine_refine_dev EXCLUDE_FROM_ALL fine_refine_dev.cpp)
  target_link_libraries(fine_refine_dev PRIVATE pc_eval_job pc_mesh nlohmann_json::nlohmann_json)
  target_compile_definitions(fine_refine_dev PRIVATE PRISMCAD_ASSETS_DIR="${PRISMCAD_ASSETS_DIR}")
endif()
