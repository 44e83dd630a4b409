# Learner tests (Catch2 v2): MODL and KL, windows, configs, training on tiny data, policies,
# Python interop, pg-train as a process. Tiny models: the whole set takes well under 3 minutes.
add_executable(test_learning modl_test.cpp data_test.cpp train_test.cpp cli_test.cpp $<TARGET_OBJECTS:pg_test_main>)
target_link_libraries(test_learning PRIVATE pg_learning pg_tasks pg_robot Catch2::Catch2)
target_include_directories(test_learning PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(test_learning PRIVATE ${PG_TEST_DEFS} PG_TRAIN_EXE="$<TARGET_FILE:pg-train>")
target_precompile_headers(test_learning PRIVATE <torch/torch.h>)
add_dependencies(test_learning pg-train)
# Passive OpenMP waiting (see apps/pg_train.cpp): spinning threads crawl on a shared machine.
catch_discover_tests(test_learning TEST_PREFIX "test_learning: " PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
