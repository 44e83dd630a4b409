# --- physics: Bullet world, State, snapshot/restore ----------------------------------------------
add_library(pg_physics
  state.cpp
  free_body.cpp
  world.cpp
  check.cpp)
target_link_libraries(pg_physics PUBLIC pg_scene PRIVATE PkgConfig::BULLET)
