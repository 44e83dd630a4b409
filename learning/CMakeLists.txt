# --- learning: episode datasets in HDF5 (robomimic layout). No Bullet, no torch here. -----------
find_package(HDF5 REQUIRED COMPONENTS C CXX)

add_library(pg_dataset dataset.cpp)
target_include_directories(pg_dataset PUBLIC ${PROJECT_SOURCE_DIR})
# Both targets: the C++ one alone fails to link (H5F_ACC_TRUNC and friends expand to C calls).
target_link_libraries(pg_dataset PUBLIC hdf5::hdf5_cpp hdf5::hdf5)

# --- data collection pieces above the simulator, built on pg_dataset ----------------------------
# EpisodeRecorder and exact episode replay (apps/record.h).
add_library(pg_record ${PROJECT_SOURCE_DIR}/apps/record.cpp)
target_link_libraries(pg_record PUBLIC pg_dataset pg_apps_common)

# Coverage of the interaction space (tasks/coverage.h) and its plot (OpenCV drawing, no GL).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(pg_coverage ${PROJECT_SOURCE_DIR}/tasks/coverage.cpp)
target_link_libraries(pg_coverage PUBLIC pg_dataset PRIVATE ${OpenCV_LIBS})
target_include_directories(pg_coverage PRIVATE ${OpenCV_INCLUDE_DIRS})

add_executable(pg-coverage ${PROJECT_SOURCE_DIR}/apps/pg_coverage.cpp)
target_link_libraries(pg-coverage PRIVATE pg_coverage pg_apps_common CLI11::CLI11)
set_target_properties(pg-coverage PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
