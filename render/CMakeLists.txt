# --- render: offscreen OSMesa renderer, camera model, PNG/MP4 output ----------------------------
# Link ONLY OSMesa for GL: libGL / OpenGL::GL on the same link line silently makes every gl call a
# no-op (GL_VERSION NULL, black images). OSMesa exports the gl* entry points itself.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

add_library(pg_render
  camera.cpp
  renderer.cpp
  video.cpp)
target_link_libraries(pg_render PUBLIC pg_physics PRIVATE PkgConfig::OSMESA opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
target_include_directories(pg_render PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(pg_render PRIVATE GL_GLEXT_PROTOTYPES)

# The renderer as a rollout::Env camera.
add_library(pg_env_camera env_camera.cpp)
target_link_libraries(pg_env_camera PUBLIC pg_render pg_rollout)
