# Render tests (Catch2 v2), added by tests/CMakeLists.txt. The guard keeps a second inclusion
# harmless.
if(TARGET test_render)
  return()
endif()
find_package(Catch2 2 REQUIRED)
include(Catch)
find_package(OpenCV REQUIRED COMPONENTS core videoio)

# Catch2's main: the shared one of tests/CMakeLists.txt when there is one.
if(TARGET pg_test_main)
  set(PG_RENDER_TEST_MAIN $<TARGET_OBJECTS:pg_test_main>)
else()
  set(PG_RENDER_TEST_MAIN main.cpp)
endif()
add_executable(test_render test_render.cpp test_video.cpp ${PG_RENDER_TEST_MAIN})
target_link_libraries(test_render PRIVATE pg_render Catch2::Catch2 ${OpenCV_LIBS})
target_include_directories(test_render PRIVATE ${OpenCV_INCLUDE_DIRS})
# The cross-process determinism test runs pg-render-frame.
add_dependencies(test_render pg-render-frame)
target_compile_definitions(test_render PRIVATE PG_RENDER_FRAME_EXE="$<TARGET_FILE:pg-render-frame>")
catch_discover_tests(test_render TEST_PREFIX "test_render: " EXTRA_ARGS ${PG_CATCH_ARGS})
