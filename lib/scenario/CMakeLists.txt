# The scenario and config schemas: what is simulated and how it is computed.
add_library(wolf_scenario src/scenario.cpp)
target_include_directories(wolf_scenario PUBLIC include)
target_link_libraries(wolf_scenario PUBLIC wolf_io wolf_dynamics wolf_sim wolf_falcon wolf_mpc wolf_tube wolf_games)
