# --- eval: the paper's evaluation protocol, tables, robustness sweeps, shards --------------------
# Above rollout/; trained models are read by a loader the program passes in (learning::LoadTrainedRun),
# so eval/ does not depend on torch.
add_library(pg_eval instances.cpp models.cpp evaluate.cpp records.cpp report.cpp outputs.cpp validate.cpp plots.cpp tsne.cpp)
target_link_libraries(pg_eval PUBLIC pg_rollout PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(pg_eval PRIVATE ${OpenCV_INCLUDE_DIRS})
# Evaluation videos need the renderer: their own library, so pg_eval stays free of GL.
add_library(pg_eval_video videos.cpp)
target_link_libraries(pg_eval_video PUBLIC pg_eval pg_env_camera)
