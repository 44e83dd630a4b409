find_package(benchmark REQUIRED)
add_executable(physics_bench physics_bench.cpp)
target_link_libraries(physics_bench PRIVATE pg_robot benchmark::benchmark)
