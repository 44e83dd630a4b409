# --- core: errors, hashing, seeded RNG, atomic files, JSON strings, build info --------------------
# Depends on nothing else in the project (nlohmann_json for json_file.h).
set(PG_GIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/git_hash.cpp)
add_custom_target(pg_git_hash
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PG_GIT_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/git_hash.cmake
  BYPRODUCTS ${PG_GIT_CPP}
  COMMENT "git hash"
  VERBATIM)
add_library(pg_core
  error.cpp
  hash.cpp
  json.cpp
  json_file.cpp
  dir_lock.cpp
  files.cpp
  progress.cpp
  ${PG_GIT_CPP})
add_dependencies(pg_core pg_git_hash)
target_include_directories(pg_core PUBLIC ${PROJECT_SOURCE_DIR})
# JSON files (json_file.h): nlohmann is header-only.
target_link_libraries(pg_core PUBLIC nlohmann_json::nlohmann_json)
