# --- learning: the LibTorch learner (Play-LMP, Play-GCBC, BC, Multitask BC). Never sees Bullet: -----
# only pg_policy, pg_spaces, pg_dataset, pg_core, torch (and OpenCV for the curve).
# Without torch: configs, data and windows, the training curve.
add_library(pg_learn_data config.cpp data.cpp curve.cpp memory.cpp)
target_link_libraries(pg_learn_data PUBLIC pg_policy pg_spaces pg_dataset pg_core
  PRIVATE nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(pg_learn_data PRIVATE ${OpenCV_INCLUDE_DIRS})

# The torch translation units (torch/torch.h precompiled: ~27 s per unit without it).
add_library(pg_learning modl.cpp nets.cpp model_io.cpp train.cpp policies.cpp run_dir.cpp latent.cpp)
# gomp: learning/policies.cpp sets the OpenMP thread count of the thread a policy acts on (the
# runtime torch and Debian's OpenBLAS use).
target_link_libraries(pg_learning PUBLIC pg_learn_data ${TORCH_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json gomp)
target_precompile_headers(pg_learning PRIVATE <torch/torch.h>)
