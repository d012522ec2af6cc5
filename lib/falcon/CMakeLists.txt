add_library(wolf_falcon src/game_evaluator.cpp src/convex_subproblem.cpp src/scvx.cpp src/falcon_config.cpp
                        src/falcon_solver.cpp src/nash_certificate.cpp
                        src/best_response_iteration.cpp)
target_include_directories(wolf_falcon PUBLIC include)
target_link_libraries(wolf_falcon PUBLIC wolf_game wolf_nlp wolf_io)
