# Learner tests (Catch2 v2): MODL and KL, windows, configs, training on tiny data, policies,
# Python interop, pg-train as a process. Tiny models: the whole set takes well under 3 minutes.
add_executable(test_learning modl_test.cpp data_test.cpp train_test.cpp cli_test.cpp $<TARGET_OBJECTS:pg_test_main>)
target_link_libraries(test_learning PRIVATE pg_learning pg_tasks pg_robot Catch2::Catch2 gomp)
target_include_directories(test_learning PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(test_learning PRIVATE ${PG_TEST_DEFS} PG_TRAIN_EXE="$<TARGET_FILE:pg-train>")
target_precompile_headers(test_learning PRIVATE <torch/torch.h>)
add_dependencies(test_learning pg-train)
# Passive OpenMP waiting (see apps/pg_train.cpp): spinning threads crawl on a shared machine.
catch_discover_tests(test_learning TEST_PREFIX "test_learning: " EXTRA_ARGS ${PG_CATCH_ARGS} PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

# Issue 16: the learning and evaluation apps as processes on hostile input (no torch in the test
# itself: it only runs the apps).
add_executable(test_learning_hardening hardening_test.cpp $<TARGET_OBJECTS:pg_test_main>)
target_link_libraries(test_learning_hardening PRIVATE pg_learn_data pg_tasks pg_robot Catch2::Catch2)
target_include_directories(test_learning_hardening PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(test_learning_hardening PRIVATE ${PG_TEST_DEFS} PG_TRAIN_EXE="$<TARGET_FILE:pg-train>"
  PG_EVAL_EXE="$<TARGET_FILE:pg-eval>" PG_ROBUSTNESS_EXE="$<TARGET_FILE:pg-robustness>" PG_PLOT_EXE="$<TARGET_FILE:pg-plot>")
add_dependencies(test_learning_hardening pg-train pg-eval pg-robustness pg-plot)
catch_discover_tests(test_learning_hardening TEST_PREFIX "test_learning_hardening: " EXTRA_ARGS ${PG_CATCH_ARGS}
  PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

# scripts/main_job.sh: settings markers and signal handling (no experiment is run).
add_test(NAME main_job_markers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/main_job_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(main_job_markers PROPERTIES TIMEOUT 300)
