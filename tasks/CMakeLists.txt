# --- tasks: the 18 tasks (checkers, samplers, experts) and the scripted play operator ----------
add_library(pg_tasks
  tasks.cpp
  experts.cpp
  operator.cpp
  play.cpp
  events.cpp)
target_link_libraries(pg_tasks PUBLIC pg_robot)
