# The file formats: strict located YAML reading and HDF5 files. The only target
# that includes yaml-cpp and HDF5; it knows no domain library.
add_library(wolf_io src/yaml_reader.cpp src/hdf5_file.cpp src/output_schema.cpp)
target_include_directories(wolf_io PUBLIC include)
target_link_libraries(wolf_io PUBLIC wolf_core PRIVATE yaml-cpp hdf5::hdf5)
