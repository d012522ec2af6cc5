add_library(wolf_tube src/tightening.cpp src/sliding_mode.cpp)
target_include_directories(wolf_tube PUBLIC include)
target_link_libraries(wolf_tube PUBLIC wolf_sim wolf_dynamics)
