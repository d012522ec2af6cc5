# The only target that includes yaml-cpp and HDF5.
add_library(wolf_io src/yaml_reader.cpp src/scenario.cpp src/hdf5_file.cpp)
target_include_directories(wolf_io PUBLIC include)
target_link_libraries(wolf_io PUBLIC wolf_dynamics wolf_sim wolf_falcon yaml-cpp PRIVATE hdf5::hdf5)
