# obs/rgb: dataset images (dataset/dataset.h), pg-render and pg-collect --obs rgb (Catch2 v2).
pg_test(test_render_data pg_render_test.cpp)
target_link_libraries(test_render_data PRIVATE pg_render pg_rollout)
target_include_directories(test_render_data PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/dataset)
target_compile_definitions(test_render_data PRIVATE PG_RENDER_EXE="$<TARGET_FILE:pg-render>")
add_dependencies(test_render_data pg-render)

# The layout as h5py sees it, with obs/rgb (Debian's python3 with python3-h5py).
set(PG_RGB_LAYOUT ${CMAKE_CURRENT_BINARY_DIR}/layout_rgb.h5)
add_test(NAME render_data_layout_write
  COMMAND pg-collect play --minutes 0.1 --slot-minutes 0.1 --obs rgb --size 16 --threads 1 --out ${PG_RGB_LAYOUT})
set_tests_properties(render_data_layout_write PROPERTIES FIXTURES_SETUP pg_rgb_layout)
add_test(NAME render_data_layout_h5py
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_dataset_layout.py ${PG_RGB_LAYOUT})
set_tests_properties(render_data_layout_h5py PROPERTIES FIXTURES_REQUIRED pg_rgb_layout
                     PASS_REGULAR_EXPRESSION "OK: play dataset, 1 episodes, 180 samples.*rgb 16 x 16")

# Camera placement: block visibility in expert frames.
pg_test(test_camera camera_test.cpp)
target_link_libraries(test_camera PRIVATE pg_render pg_tasks)
target_include_directories(test_camera PRIVATE ${PROJECT_SOURCE_DIR}/tests)
