configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/wolf/core/version.hpp @ONLY)
add_library(wolf_core src/error.cpp src/statistics.cpp)
target_include_directories(wolf_core PUBLIC include ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(wolf_core PUBLIC Eigen3::Eigen)
