find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2's main, compiled once.
add_library(pg_test_main OBJECT main.cpp)
target_link_libraries(pg_test_main PUBLIC Catch2::Catch2)

# Paths the tests need: the apps they run as processes, the models, the golden files.
set(PG_TEST_DEFS
  PG_SIM_EXE="$<TARGET_FILE:pg-sim>"
  PG_COLLECT_EXE="$<TARGET_FILE:pg-collect>"
  PG_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PG_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")

function(pg_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:pg_test_main>)
  target_link_libraries(${name} PRIVATE pg_robot Catch2::Catch2)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ${PG_TEST_DEFS})
  add_dependencies(${name} pg-sim pg-collect)
  catch_discover_tests(${name} TEST_PREFIX "${name}: " EXTRA_ARGS ${PG_CATCH_ARGS})
endfunction()

# Every test case runs as its own ctest, its name as the filter; a name that does not reach the
# binary intact (a ';' splits it into two CMake list items) matches nothing, which Catch2 v2
# reports as a pass. --warn NoTests makes that a failure. Twenty test cases never ran that way.
set(PG_CATCH_ARGS --warn NoTests)

pg_test(test_scene scene/load_model_test.cpp)
pg_test(test_physics physics/state_test.cpp physics/determinism_test.cpp physics/sanity_test.cpp physics/finger_range_test.cpp)
target_link_libraries(test_physics PRIVATE pg_tasks)
pg_test(test_robot robot/arm_test.cpp robot/control_test.cpp)
pg_test(test_tasks tasks/checker_test.cpp tasks/grasp_test.cpp tasks/opposite_test.cpp tasks/events_test.cpp tasks/button_goal_test.cpp
  tasks/operator_test.cpp)
target_link_libraries(test_tasks PRIVATE pg_tasks pg_policy)
# pg-coverage --tasks on a short play run: the report finds events (counting rule: tests/tasks/events_test.cpp).
set(PG_TASKS_PLAY ${CMAKE_CURRENT_BINARY_DIR}/tasks_play.h5)
add_test(NAME coverage_tasks_play
  COMMAND pg-collect play --minutes 3 --slot-minutes 3 --seed 5 --threads 1 --out ${PG_TASKS_PLAY})
set_tests_properties(coverage_tasks_play PROPERTIES FIXTURES_SETUP pg_tasks_play)
add_test(NAME coverage_tasks_report COMMAND pg-coverage --tasks ${PG_TASKS_PLAY})
set_tests_properties(coverage_tasks_report PROPERTIES FIXTURES_REQUIRED pg_tasks_play
  PASS_REGULAR_EXPRESSION "play, 3.0 minutes.*push_(red|green|blue) +[1-9].*tasks below 10 events per hour: ([0-9]|10)[^0-9]")
pg_test(test_apps apps/pg_sim_test.cpp apps/common_test.cpp apps/pg_collect_test.cpp)
target_link_libraries(test_apps PRIVATE pg_apps_common pg_rollout)

pg_test(test_rollout rollout/rollout_test.cpp rollout/collect_test.cpp)
target_link_libraries(test_rollout PRIVATE pg_rollout)

pg_test(test_eval eval/eval_test.cpp eval/tsne_test.cpp)
target_link_libraries(test_eval PRIVATE pg_eval)
target_compile_definitions(test_eval PRIVATE PG_EVAL_EXE="$<TARGET_FILE:pg-eval>" PG_ROBUSTNESS_EXE="$<TARGET_FILE:pg-robustness>")
add_dependencies(test_eval pg-eval pg-robustness)

# Each library links on its own.
add_subdirectory(link)

# Datasets, recording/replay, coverage.
add_subdirectory(dataset)

# Hardening (issue 11): full disks, damaged/foreign HDF5, hostile models and options, fuzz inputs.
pg_test(test_hardening hardening/hardening_test.cpp hardening/full_disk_test.cpp hardening/fuzz_regressions_test.cpp)
target_link_libraries(test_hardening PRIVATE pg_rollout pg_apps_common pg_dataset pg_eval)
target_include_directories(test_hardening PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/dataset ${CMAKE_CURRENT_SOURCE_DIR}/hardening)
target_compile_definitions(test_hardening PRIVATE
  PG_RENDER_EXE="$<TARGET_FILE:pg-render>"
  PG_COVERAGE_EXE="$<TARGET_FILE:pg-coverage>"
  PG_RENDER_FRAME_EXE="$<TARGET_FILE:pg-render-frame>"
  PG_IMPORT_EXE="$<TARGET_FILE:pg-import>")
add_dependencies(test_hardening pg-render pg-coverage pg-render-frame pg-import)

if(NOT PG_SKIP_RENDER_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()

# Camera images in datasets: obs/rgb, pg-render, pg-collect --obs rgb.
add_subdirectory(render_data)

# The learner (LibTorch).
add_subdirectory(learning)
