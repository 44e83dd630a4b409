# Every library links on its own: each program links exactly one project library (and what that
# library declares), so a missing dependency is a link error here, not in some later user.
foreach(lib core dataset policy)
  add_executable(link_${lib} link_${lib}.cpp)
  target_link_libraries(link_${lib} PRIVATE pg_${lib})
endforeach()
add_test(NAME link_core COMMAND link_core)
add_test(NAME link_dataset COMMAND link_dataset ${PROJECT_SOURCE_DIR}/tests/data/tiny_play.h5)
add_test(NAME link_policy COMMAND link_policy)
