# wolf_integration_test(<name> [SLOW <Suite.Name>...]): tests/integration/<name>.cpp
# against the whole runner, labelled `integration` except the SLOW cases.
function(wolf_integration_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SLOW")
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE wolf_runner GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE WOLF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  wolf_discover_tests(${name} integration SLOW ${arg_SLOW} PROPERTIES TIMEOUT 600)
endfunction()

wolf_integration_test(test_run_file)
wolf_integration_test(test_falcon_run)
wolf_integration_test(test_space_game_runs SLOW
                      JammingGame.DetectionBoundIsActiveInTheFalconSolution)
wolf_integration_test(test_receding_horizon)
# It replaces malloc, as the sanitizers do.
if(NOT WOLF_SANITIZE)
  wolf_integration_test(test_allocation_free)
endif()
wolf_integration_test(test_hostile_inputs SLOW
                      ShippedInputs/HostileInputs.AreAcceptedOrRefusedWithLocatedErrors/*)
wolf_integration_test(test_wolf_run SLOW
                      WolfRun.CrossingGameKeepsTheKeepOutAndTheErrorInsideTheTube
                      WolfRun.TheTubesCoverAModelErrorInMass
                      WolfRun.SpaceGamesRunInEveryMode
                      WolfRun.ABindingBudgetIsPacedKeptAndSpentByTheRecedingHorizon
                      WolfRun.TheBaselineViolatesWhereWolfDoesNot
                      WolfRun.TheAuditFlagsATubeSizedBelowTheFlownDisturbance)

# Command-line behaviour: exit codes 0 / 1 / 2, located errors, a file h5py reads.
add_test(NAME cli_exit_codes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:wolf>
                 ${PROJECT_SOURCE_DIR})

# Regression runs of every shipped scenario against tests/regression/*.h5
# (regenerate with scripts/regression.sh --update).
add_test(NAME regression_golden_files
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/regression.sh $<TARGET_FILE:wolf>)

add_test(NAME plots COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plots.sh ${PROJECT_SOURCE_DIR})
add_test(NAME paper_figures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_paper_figures.sh $<TARGET_FILE:wolf>
                 ${PROJECT_SOURCE_DIR})

# The games' metrics against their recomputation from the truth states.
add_test(NAME games_metrics_check
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_metrics_check.sh ${PROJECT_SOURCE_DIR})

add_test(NAME montecarlo_campaigns
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_montecarlo.sh $<TARGET_FILE:wolf>
                 ${PROJECT_SOURCE_DIR})

# The Slurm backend on a one-node cluster started (and stopped) by the test.
add_test(NAME montecarlo_slurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm.sh $<TARGET_FILE:wolf>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(montecarlo_slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
set_tests_properties(cli_exit_codes plots paper_figures games_metrics_check montecarlo_campaigns
                     PROPERTIES LABELS integration)
set_tests_properties(regression_golden_files montecarlo_slurm PROPERTIES LABELS slow)

# The method's libraries name no game, and lib/io links no domain library.
add_test(NAME generic_libraries_name_no_game
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_generic_libraries.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(generic_libraries_name_no_game PROPERTIES LABELS integration)
# The sweep walks the shipped files' key paths itself.
target_link_libraries(test_hostile_inputs PRIVATE yaml-cpp)
