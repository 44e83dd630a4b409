# --- eval: the paper's evaluation protocol, tables, robustness sweeps, shards --------------------
# Above rollout/; trained models are loaded through a loader that learning/ registers, so eval/
# does not depend on torch.
add_library(pg_eval instances.cpp models.cpp evaluate.cpp validate.cpp plots.cpp tsne.cpp)
target_link_libraries(pg_eval PUBLIC pg_rollout PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(pg_eval PRIVATE ${OpenCV_INCLUDE_DIRS})
