# The receding-horizon planner: the game re-solved from each measurement.
add_library(wolf_mpc src/receding_horizon.cpp src/receding_horizon_config.cpp)
target_include_directories(wolf_mpc PUBLIC include)
target_link_libraries(wolf_mpc PUBLIC wolf_falcon wolf_game wolf_dynamics wolf_io)
