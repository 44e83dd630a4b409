find_package(benchmark REQUIRED)
add_executable(physics_bench physics_bench.cpp)
target_link_libraries(physics_bench PRIVATE pg_robot benchmark::benchmark)

# Learner: ms per training step (C++ and the same models in Python), policy step at batch 1.
add_executable(learning_bench learning_bench.cpp)
target_link_libraries(learning_bench PRIVATE pg_learning)
target_compile_definitions(learning_bench PRIVATE PG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_precompile_headers(learning_bench REUSE_FROM pg_learning)
# Side-by-side comparison with MuJoCo (Debian libmujoco-dev): a benchmark-only dependency,
# skipped when the package is missing. (Debian's mujocoConfig.cmake names a missing include
# directory, /usr/include/libqhull_r, which CMake rejects: find the header and library directly.)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  add_executable(mujoco_compare mujoco_compare.cpp)
  target_include_directories(mujoco_compare PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(mujoco_compare PRIVATE pg_robot ${MUJOCO_LIBRARY})
  target_compile_definitions(mujoco_compare PRIVATE PG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
else()
  message(STATUS "libmujoco-dev not found: benchmarks/mujoco_compare is not built")
endif()

# A trained policy's closed-loop rollout beside its demonstration, step by step (diagnostic).
add_executable(policy_trace policy_trace.cpp)
target_link_libraries(policy_trace PRIVATE pg_learning pg_eval)
