# --- render: offscreen OSMesa renderer, camera model, PNG/MP4 output ----------------------------
# Link ONLY OSMesa for GL: libGL / OpenGL::GL on the same link line silently makes every gl call a
# no-op (GL_VERSION NULL, black images). OSMesa exports the gl* entry points itself.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

add_library(pg_render
  camera.cpp
  renderer.cpp
  video.cpp)
target_link_libraries(pg_render PUBLIC pg_physics PRIVATE PkgConfig::OSMESA ${OpenCV_LIBS})
target_include_directories(pg_render PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(pg_render PRIVATE GL_GLEXT_PROTOTYPES)

# pg-render-frame: one state to a PNG / image hash (also the cross-process determinism helper).
add_executable(pg-render-frame ${PROJECT_SOURCE_DIR}/apps/pg_render_frame.cpp)
target_link_libraries(pg-render-frame PRIVATE pg_render pg_apps_common CLI11::CLI11)
set_target_properties(pg-render-frame PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(PG_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(render_bench ${PROJECT_SOURCE_DIR}/benchmarks/render_bench.cpp)
  target_link_libraries(render_bench PRIVATE pg_render benchmark::benchmark)
  set_target_properties(render_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
endif()

# The render tests live in tests/render (added by tests/CMakeLists.txt).
