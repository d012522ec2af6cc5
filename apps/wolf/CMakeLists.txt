add_executable(wolf main.cpp)
target_link_libraries(wolf PRIVATE wolf_runner CLI11::CLI11)
