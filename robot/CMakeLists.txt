# --- robot: action and observation spaces, kinematics, IK, scripted waypoint motions -----------
# The spaces alone (names, bounds; no physics), for layers that never see the simulator.
add_library(pg_spaces spaces.cpp)
target_include_directories(pg_spaces PUBLIC ${PROJECT_SOURCE_DIR})

add_library(pg_robot
  arm.cpp
  control.cpp
  script.cpp)
target_link_libraries(pg_robot PUBLIC pg_physics pg_spaces)
