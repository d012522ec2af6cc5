add_executable(test_run_file test_run_file.cpp)
target_link_libraries(test_run_file PRIVATE wolf_runner GTest::gtest_main)
gtest_discover_tests(test_run_file DISCOVERY_TIMEOUT 60)

# Command-line behaviour: exit codes 0 / 1 / 2, located errors, a file h5py reads.
add_test(NAME cli_exit_codes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:wolf>
                 ${PROJECT_SOURCE_DIR})

add_executable(test_falcon_run test_falcon_run.cpp)
target_link_libraries(test_falcon_run PRIVATE wolf_runner GTest::gtest_main)
target_compile_definitions(test_falcon_run PRIVATE WOLF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_falcon_run DISCOVERY_TIMEOUT 60)

add_executable(test_space_game_runs test_space_game_runs.cpp)
target_link_libraries(test_space_game_runs PRIVATE wolf_runner GTest::gtest_main)
target_compile_definitions(test_space_game_runs PRIVATE WOLF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_space_game_runs DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(test_receding_horizon test_receding_horizon.cpp)
target_link_libraries(test_receding_horizon PRIVATE wolf_runner GTest::gtest_main)
target_compile_definitions(test_receding_horizon PRIVATE WOLF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_receding_horizon DISCOVERY_TIMEOUT 60)

# Regression runs of every shipped scenario against tests/regression/*.h5
# (regenerate with scripts/regression.sh --update).
add_test(NAME regression_golden_files
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/regression.sh $<TARGET_FILE:wolf>)

add_test(NAME plots COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plots.sh ${PROJECT_SOURCE_DIR})

add_test(NAME montecarlo_campaigns
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_montecarlo.sh $<TARGET_FILE:wolf>
                 ${PROJECT_SOURCE_DIR})

add_executable(test_wolf_run test_wolf_run.cpp)
target_link_libraries(test_wolf_run PRIVATE wolf_runner GTest::gtest_main)
target_compile_definitions(test_wolf_run PRIVATE WOLF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_wolf_run DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The Slurm backend on a one-node cluster started (and stopped) by the test.
add_test(NAME montecarlo_slurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm.sh $<TARGET_FILE:wolf>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(montecarlo_slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
