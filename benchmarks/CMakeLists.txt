find_package(benchmark REQUIRED)
add_executable(physics_bench physics_bench.cpp)
target_link_libraries(physics_bench PRIVATE pg_robot benchmark::benchmark)

# Learner: ms per training step (C++ and the same models in Python), policy step at batch 1.
add_executable(learning_bench learning_bench.cpp)
target_link_libraries(learning_bench PRIVATE pg_learning)
target_compile_definitions(learning_bench PRIVATE PG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_precompile_headers(learning_bench REUSE_FROM pg_learning)
