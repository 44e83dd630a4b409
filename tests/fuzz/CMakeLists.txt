# libFuzzer harnesses (clang only): configured by scripts/fuzz.sh with -DPG_FUZZ=ON, which compiles
# the whole project with -fsanitize=address,undefined,fuzzer-no-link. Seed corpora: corpus/<name>/.
function(pg_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE PG_MODELS_DIR="${PG_MODELS_DIR}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

pg_fuzzer(fuzz_action_csv pg_apps_common)
pg_fuzzer(fuzz_scene pg_scene)
pg_fuzzer(fuzz_urdf pg_scene)
pg_fuzzer(fuzz_state pg_physics)
pg_fuzzer(fuzz_dataset pg_dataset)
pg_fuzzer(fuzz_json pg_core)
pg_fuzzer(fuzz_records pg_eval)
add_custom_target(fuzzers DEPENDS fuzz_action_csv fuzz_scene fuzz_urdf fuzz_state fuzz_dataset fuzz_json fuzz_records)
