# --- dataset: episode datasets in HDF5 (robomimic layout) and coverage. No Bullet, no torch. ----
add_library(pg_dataset dataset.cpp writer.cpp reader.cpp import.cpp)
# Both HDF5 targets: the C++ one alone fails to link (H5F_ACC_TRUNC and friends expand to C calls).
target_link_libraries(pg_dataset PUBLIC pg_core hdf5::hdf5_cpp hdf5::hdf5)

# Coverage of the interaction space and its plot (OpenCV drawing, no GL).
add_library(pg_coverage coverage.cpp)
target_link_libraries(pg_coverage PUBLIC pg_dataset PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(pg_coverage PRIVATE ${OpenCV_INCLUDE_DIRS})
