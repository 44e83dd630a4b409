# --- apps: thin command-line programs over the libraries; each links only what it uses ----------
add_library(pg_apps_common common.cpp)
target_link_libraries(pg_apps_common PUBLIC pg_robot)

function(pg_app name src)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE pg_apps_common CLI11::CLI11 ${ARGN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endfunction()

# pg-sim without the renderer: OSMesa (LLVM) and OpenCV (ffmpeg, gdal, ...) cost ~0.5 s of dynamic
# linking at every start. Runs with --video/--frames are handed over (exec, before main) to
# pg-sim-render, the same source linked with the renderer. See apps/sim_light/.
pg_app(pg-sim pg_sim.cpp pg_rollout)
target_sources(pg-sim PRIVATE sim_light/forward.cpp)
target_include_directories(pg-sim BEFORE PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/sim_light)
pg_app(pg-sim-render pg_sim.cpp pg_rollout pg_render)
add_dependencies(pg-sim pg-sim-render)
pg_app(pg-collect pg_collect.cpp pg_rollout pg_env_camera)
pg_app(pg-render pg_render.cpp pg_rollout pg_render)
pg_app(pg-coverage pg_coverage.cpp pg_coverage pg_dataset pg_tasks)
pg_app(pg-render-frame pg_render_frame.cpp pg_render)
pg_app(pg-train pg_train.cpp pg_learning pg_eval nlohmann_json::nlohmann_json)
pg_app(pg-eval pg_eval.cpp pg_eval pg_eval_video pg_env_camera pg_learning nlohmann_json::nlohmann_json)
pg_app(pg-robustness pg_eval.cpp pg_eval pg_eval_video pg_env_camera pg_learning nlohmann_json::nlohmann_json)
target_compile_definitions(pg-robustness PRIVATE PG_ROBUSTNESS)
pg_app(pg-plot pg_plot.cpp pg_eval pg_learning)
pg_app(pg-import pg_import.cpp pg_dataset)
