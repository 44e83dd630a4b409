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

# Every shared dependency is found once here; each folder's CMakeLists builds its own targets.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
pkg_check_modules(CONSOLE_BRIDGE REQUIRED IMPORTED_TARGET console_bridge)
find_package(assimp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Torch REQUIRED)              # libtorch-dev (learning/ only)
find_package(nlohmann_json 3 REQUIRED)   # configs in learning/

option(PG_BUILD_TESTS "Build the tests" ON)
option(PG_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(PG_FUZZ "Build the libFuzzer harnesses (clang; see scripts/fuzz.sh)" OFF)

set(PG_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/models")

# Layers, in dependency order (each only uses the ones above it):
add_subdirectory(core)      # errors, hashing, Rng, atomic files, build info
add_subdirectory(scene)     # Model: scene file, URDF, meshes, Bullet-free kinematics
add_subdirectory(physics)   # State, Bullet World, exact restore
add_subdirectory(robot)     # arm IK, action and observation spaces, scripted motions
add_subdirectory(tasks)     # the 18 tasks, samplers, experts, play operator
add_subdirectory(dataset)   # HDF5 episode datasets and coverage (no Bullet)
add_subdirectory(rollout)   # Env, Policy, episodes in parallel, recording and replay
add_subdirectory(learning)  # LibTorch learner: Play-LMP, Play-GCBC, BC, Multitask BC (no Bullet)
add_subdirectory(render)    # OSMesa renderer, camera, PNG / MP4
add_subdirectory(eval)      # evaluation protocol, tables, robustness sweeps
add_subdirectory(apps)      # the command-line programs
add_subdirectory(python)    # the `playground` Python module (pybind11)

if(PG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PG_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(PG_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
