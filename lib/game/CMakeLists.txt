add_library(wolf_game src/game.cpp src/quadratic_cost.cpp src/space_geometry.cpp)
target_include_directories(wolf_game PUBLIC include)
target_link_libraries(wolf_game PUBLIC wolf_dynamics)
