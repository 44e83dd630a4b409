# --- scene: Model loading (URDF, meshes, scene file) and Bullet-free kinematics -----------------
add_library(pg_scene
  load_model.cpp
  urdf.cpp
  mesh.cpp
  kinematics.cpp)
target_compile_definitions(pg_scene PRIVATE PG_MODELS_DIR="${PG_MODELS_DIR}")
target_link_libraries(pg_scene PUBLIC pg_core Eigen3::Eigen PRIVATE ${urdfdom_LIBRARIES} PkgConfig::CONSOLE_BRIDGE assimp::assimp)
target_include_directories(pg_scene PRIVATE ${urdfdom_INCLUDE_DIRS})
