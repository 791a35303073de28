# pc_data: training data. For now the synthetic generator (synth*: recipes x template loops, exact
# geometry, ground truth and input SDF); the DeepCAD / Fusion 360 Gallery importers will be added to
# this explicit list later. Links no solver, OCCT, VTK or torch, so it builds with PRISMCAD_TRAIN_ONLY
# (prismcad-train generates data on the fly). It uses the Sample / SampleSource types of
# core/net/sample.h (target pc_net_samples, torch-free).
add_library(pc_data STATIC
  synth_loops.cpp
  synth_model.cpp
  synth.cpp
  synth_source.cpp
)
target_link_libraries(pc_data PUBLIC pc_net_samples pc_recipe pc_sketch_geom pc_voxel pc_common
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)

# DeepCAD JSON and Fusion 360 Gallery reconstruction JSON importers (parsing only, no OCCT: the solid
# is built by core/cad/sequence_build).
target_sources(pc_data PRIVATE
  import_loops.cpp
  import_cad_json.cpp
)
