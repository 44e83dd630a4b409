# --- apps: thin command-line programs over the libraries; each links only what it uses ----------
add_library(pg_apps_common common.cpp)
target_link_libraries(pg_apps_common PUBLIC pg_robot)

function(pg_app name src)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE pg_apps_common CLI11::CLI11 ${ARGN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endfunction()

pg_app(pg-sim pg_sim.cpp pg_rollout pg_render)
pg_app(pg-collect pg_collect.cpp pg_rollout pg_render)
pg_app(pg-render pg_render.cpp pg_rollout pg_render)
pg_app(pg-coverage pg_coverage.cpp pg_coverage)
pg_app(pg-render-frame pg_render_frame.cpp pg_render)
pg_app(pg-import pg_import.cpp pg_dataset)
