# pc_eval: evaluation like the paper's Table 1. Metrics (IoU, Chamfer), the JSONL results file (append,
# resume, merge), summary tables, the inputs of a run (expansion, jobs, shards, loading) and the batch
# driver. No LibTorch: evaluating a job with the Reconstructor is pc_eval_job, below.
add_library(pc_eval STATIC
  metrics.cpp
  eval_record.cpp
  results_file.cpp
  summary_table.cpp
  eval_inputs.cpp
  eval_rotation.cpp
  eval_batch.cpp
  intent_score.cpp
)
target_link_libraries(pc_eval PUBLIC pc_cad pc_model pc_data pc_input pc_mesh pc_voxel pc_common
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)

# One job end to end with the Reconstructor: pc_eval_job (pc_infer needs LibTorch through pc_net). A
# target of its own, so pc_eval's users (and tests) need neither LibTorch nor the inference code.
if(TARGET pc_infer)
  add_library(pc_eval_job STATIC eval_job.cpp)
  target_link_libraries(pc_eval_job PUBLIC pc_eval pc_infer pc_cad pc_mesh pc_voxel pc_common)
endif()
