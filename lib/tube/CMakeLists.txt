add_library(wolf_tube src/tightening.cpp src/sliding_mode.cpp src/tube_model.cpp src/robust_game.cpp src/wolf_config.cpp
                      src/robust_constraints.cpp src/plan_reference.cpp)
target_include_directories(wolf_tube PUBLIC include)
target_link_libraries(wolf_tube PUBLIC wolf_game wolf_sim wolf_dynamics wolf_io)
