# Dataset, recording/replay and coverage tests (Catch2 v2), added by tests/CMakeLists.txt.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

# A test-only tool: writes synthetic / recorded / foreign datasets (kill test, layout check).
add_executable(pg-test-write-dataset write_dataset_helper.cpp)
target_link_libraries(pg-test-write-dataset PRIVATE pg_rollout pg_apps_common)
target_include_directories(pg-test-write-dataset PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(pg-test-write-dataset PRIVATE PG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

pg_test(test_dataset dataset_test.cpp record_test.cpp kill_test.cpp coverage_test.cpp)
target_link_libraries(test_dataset PRIVATE pg_rollout pg_coverage ${OpenCV_LIBS})
target_include_directories(test_dataset PRIVATE ${PROJECT_SOURCE_DIR}/tests ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(test_dataset PRIVATE
  PG_WRITE_DATASET_EXE="$<TARGET_FILE:pg-test-write-dataset>"
  PG_COVERAGE_EXE="$<TARGET_FILE:pg-coverage>"
  PG_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(test_dataset pg-test-write-dataset pg-coverage)

# The layout as h5py sees it (Debian's python3 with python3-h5py): a recorded dataset must pass,
# a foreign HDF5 file must fail.
set(PG_LAYOUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME dataset_layout_write COMMAND pg-test-write-dataset --record ${PG_LAYOUT_DIR}/layout_recorded.h5 120)
add_test(NAME dataset_layout_write_foreign COMMAND pg-test-write-dataset --foreign ${PG_LAYOUT_DIR}/layout_foreign.h5)
set_tests_properties(dataset_layout_write dataset_layout_write_foreign PROPERTIES FIXTURES_SETUP pg_layout)
set_tests_properties(dataset_layout_write_foreign PROPERTIES DEPENDS dataset_layout_write)
add_test(NAME dataset_layout_h5py
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_dataset_layout.py ${PG_LAYOUT_DIR}/layout_recorded.h5)
add_test(NAME dataset_layout_h5py_rejects_foreign
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_dataset_layout.py ${PG_LAYOUT_DIR}/layout_foreign.h5)
# The checker must refuse it, naming what is missing (the exit code is checked by the script's own
# test below: a crash would not print this).
set_tests_properties(dataset_layout_h5py_rejects_foreign PROPERTIES PASS_REGULAR_EXPRESSION "/data: missing")
add_test(NAME dataset_layout_h5py_golden
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_dataset_layout.py ${PROJECT_SOURCE_DIR}/tests/data/tiny_play.h5)
set_tests_properties(dataset_layout_h5py dataset_layout_h5py_rejects_foreign PROPERTIES FIXTURES_REQUIRED pg_layout)
