add_library(wolf_runner src/build_agents.cpp src/build_game.cpp src/run_file.cpp
                        src/propagate_run.cpp src/falcon_run.cpp
                        src/constraint_metrics.cpp src/summarize.cpp
                        src/tube_game.cpp src/tube_audit.cpp src/game_run.cpp
                        src/horizon_run.cpp src/output_schema.cpp)
target_include_directories(wolf_runner PUBLIC include)
target_link_libraries(wolf_runner PUBLIC wolf_scenario wolf_games wolf_mpc wolf_io wolf_sim wolf_dynamics wolf_falcon wolf_tube)
