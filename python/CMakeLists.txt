# --- python: the `playground` module (pybind11) over the libraries ------------------------------
# build/python/playground/ is the package: __init__.py (spaces, the Gymnasium-style Env) and the
# compiled _core. Use it with PYTHONPATH=build/python /usr/bin/python3 (Debian's interpreter: the
# module is built for its headers and ABI), or `cmake --install build` (PG_PYTHON_INSTALL_DIR).
# Debian's interpreter, not whatever python3 comes first on PATH (pyenv and the like).
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)  # Debian's pybind11-dev

# The libraries end up in a shared object: compile them position independent (the same code and
# the same floating-point results as before; only how addresses are formed changes).
set_target_properties(pg_core pg_scene pg_physics pg_spaces pg_robot pg_tasks pg_dataset pg_policy
  pg_rollout pg_learn_data pg_learning pg_render pg_env_camera pg_eval
  PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(PG_PY_DIR ${PROJECT_BINARY_DIR}/python/playground)
pybind11_add_module(_core MODULE module.cpp sim.cpp data.cpp eval.cpp)
target_link_libraries(_core PRIVATE pg_rollout pg_env_camera pg_learning pg_eval)
# Keep the static libraries' symbols (Bullet's, ours) out of the module's dynamic symbol table,
# so nothing clashes with other extensions loaded into the same interpreter.
target_link_options(_core PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PG_PY_DIR})

# The pure-Python part of the package, copied next to _core at build time.
set(PG_PY_SOURCES playground/__init__.py playground/spaces.py playground/env.py)
set(PG_PY_COPIES)
foreach(f ${PG_PY_SOURCES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${PG_PY_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${PG_PY_DIR}/${name}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f} VERBATIM)
  list(APPEND PG_PY_COPIES ${PG_PY_DIR}/${name})
endforeach()
add_custom_target(playground_py ALL DEPENDS ${PG_PY_COPIES})
add_dependencies(_core playground_py)

# Relative to CMAKE_INSTALL_PREFIX: /usr/local/lib/python3.X/dist-packages by default, which
# Debian's interpreter searches.
set(PG_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where cmake --install puts the playground package")
install(TARGETS _core LIBRARY DESTINATION ${PG_PYTHON_INSTALL_DIR}/playground)
install(FILES ${PG_PY_SOURCES} DESTINATION ${PG_PYTHON_INSTALL_DIR}/playground)

if(PG_BUILD_TESTS)
  enable_testing()  # (the top level enables it after the layers; this directory comes before)
  # Python tests: Debian's interpreter, the build tree's package; run by pytest (Debian's
  # python3-pytest, installed by scripts/setup.sh) when it is there, else by plain unittest (the
  # tests are unittest cases, which pytest collects).
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE PG_NO_PYTEST OUTPUT_QUIET ERROR_QUIET)
  if(PG_NO_PYTEST)
    set(PG_PY_RUNNER ${Python3_EXECUTABLE})
    message(STATUS "python3-pytest not found: the Python tests run under unittest")
  else()
    set(PG_PY_RUNNER ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider)
  endif()
  add_executable(pg_policy_actions tests/policy_actions.cpp)
  target_link_libraries(pg_policy_actions PRIVATE pg_learning pg_dataset)
  add_dependencies(pg_policy_actions _core pg-train pg-collect pg-eval)  # what the tests run
  set(PG_PY_ENV "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "OMP_WAIT_POLICY=PASSIVE"
    "PG_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "PG_TRAIN_EXE=$<TARGET_FILE:pg-train>" "PG_COLLECT_EXE=$<TARGET_FILE:pg-collect>"
    "PG_EVAL_EXE=$<TARGET_FILE:pg-eval>"
    "PG_POLICY_ACTIONS_EXE=$<TARGET_FILE:pg_policy_actions>")
  foreach(t env rollout dataset policy eval render example)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${t}.py)
      add_test(NAME python_${t} COMMAND ${PG_PY_RUNNER} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${t}.py)
      set_tests_properties(python_${t} PROPERTIES ENVIRONMENT "${PG_PY_ENV}" TIMEOUT 300)
    endif()
  endforeach()
endif()
