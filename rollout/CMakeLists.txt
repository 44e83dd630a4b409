# --- rollout: Env, Policy, episode specs, RunEpisodes, recording and exact replay ---------------
# Above tasks/ and dataset/, below render/, learning/ and apps/. No GL here: an Env that needs
# images is given an ImageSource (render/env_camera.h implements one).

# The Policy interface alone (arrays in, actions out; no simulator), for learning/ and bindings.
add_library(pg_policy policy.cpp)
target_link_libraries(pg_policy PUBLIC pg_spaces)

add_library(pg_rollout
  env.cpp
  episode.cpp
  perturb.cpp
  agents.cpp
  record.cpp
  collect.cpp)
target_link_libraries(pg_rollout PUBLIC pg_policy pg_tasks pg_dataset Threads::Threads)
