cmake_minimum_required(VERSION 3.22)
project(playground LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Determinism: no fused multiply-add contraction, no fast-math, no -march=native (see README).
add_compile_options(-ffp-contract=off -fno-fast-math -Wall -Wextra -Wno-unused-parameter)
foreach(flag -ffast-math -march=native -mfma)
  if(CMAKE_CXX_FLAGS MATCHES "${flag}")
    message(FATAL_ERROR "${flag} breaks bit-reproducibility; remove it from CMAKE_CXX_FLAGS")
  endif()
endforeach()

find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
pkg_check_modules(CONSOLE_BRIDGE REQUIRED IMPORTED_TARGET console_bridge)
find_package(assimp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

option(PG_BUILD_TESTS "Build the tests" ON)
option(PG_BUILD_BENCHMARKS "Build the benchmarks" ON)

set(PG_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/models")

# --- scene: Model loading (URDF, meshes, scene file) and Bullet-free kinematics -------------
add_library(pg_scene
  scene/load_model.cpp
  scene/kinematics.cpp)
target_include_directories(pg_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pg_scene PRIVATE PG_MODELS_DIR="${PG_MODELS_DIR}")
target_link_libraries(pg_scene PUBLIC Eigen3::Eigen PRIVATE ${urdfdom_LIBRARIES} PkgConfig::CONSOLE_BRIDGE assimp::assimp)
target_include_directories(pg_scene PRIVATE ${urdfdom_INCLUDE_DIRS})

# --- physics: Bullet world, State, snapshot/restore ------------------------------------------
add_library(pg_physics
  physics/state.cpp
  physics/world.cpp)
target_link_libraries(pg_physics PUBLIC pg_scene PRIVATE PkgConfig::BULLET)

# --- robot: kinematics, IK, action and observation spaces -------------------------------------
add_library(pg_robot
  robot/arm.cpp
  robot/control.cpp
  robot/script.cpp)
target_link_libraries(pg_robot PUBLIC pg_physics)

# --- tasks: the 18 tasks (checkers, samplers, experts) and the scripted play operator --------
add_library(pg_tasks
  tasks/tasks.cpp
  tasks/experts.cpp
  tasks/operator.cpp
  tasks/play.cpp)
target_link_libraries(pg_tasks PUBLIC pg_robot)

# The commit the binaries are built from, recorded in every dataset and run directory.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE PG_GIT_HASH OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE PG_GIT_DIRTY OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT PG_GIT_HASH)
  set(PG_GIT_HASH "unknown")
elseif(PG_GIT_DIRTY)
  set(PG_GIT_HASH "${PG_GIT_HASH}-dirty")
endif()

# --- apps --------------------------------------------------------------------------------------
add_library(pg_apps_common apps/common.cpp)
set_source_files_properties(apps/common.cpp PROPERTIES COMPILE_DEFINITIONS PG_GIT_HASH="${PG_GIT_HASH}")
target_link_libraries(pg_apps_common PUBLIC pg_robot)

add_executable(pg-sim apps/pg_sim.cpp)
target_link_libraries(pg-sim PRIVATE pg_apps_common pg_render CLI11::CLI11)

# --- render: offscreen OSMesa renderer, PNG/MP4 output (render/CMakeLists.txt) ---------------
add_subdirectory(render)

# --- learning: HDF5 datasets, episode recording/replay, coverage (learning/CMakeLists.txt) ----
add_subdirectory(learning)
target_link_libraries(pg-sim PRIVATE pg_record)

add_executable(pg-collect apps/pg_collect.cpp)
target_link_libraries(pg-collect PRIVATE pg_tasks pg_record CLI11::CLI11 Threads::Threads)

# pg-render: adds obs/rgb images to a dataset by exact re-simulation; pg-collect --obs rgb renders too.
add_executable(pg-render apps/pg_render.cpp)
target_link_libraries(pg-render PRIVATE pg_render pg_record CLI11::CLI11 Threads::Threads)
target_link_libraries(pg-collect PRIVATE pg_render)

if(PG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PG_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
