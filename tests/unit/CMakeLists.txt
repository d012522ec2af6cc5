# wolf_unit_test(<name> <libraries>... [SLOW <Suite.Name>...]): tests/unit/<name>.cpp,
# labelled `unit` except the cases named after SLOW (labelled `slow`).
function(wolf_unit_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SLOW")
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${arg_UNPARSED_ARGUMENTS} GTest::gtest_main)
  wolf_discover_tests(${name} unit SLOW ${arg_SLOW})
endfunction()

wolf_unit_test(test_relative_orbit wolf_sim wolf_dynamics)
wolf_unit_test(test_attitude wolf_sim wolf_dynamics)
wolf_unit_test(test_jacobians wolf_dynamics)
wolf_unit_test(test_truth_simulator wolf_sim wolf_dynamics)
wolf_unit_test(test_scenario_loading wolf_scenario GTest::gmock)
wolf_unit_test(test_falcon_lq wolf_falcon)
wolf_unit_test(test_ipopt_solver wolf_nlp)
wolf_unit_test(test_sparse_ldl wolf_nlp)
wolf_unit_test(test_falcon_nonlinear wolf_falcon wolf_games wolf_sim SLOW
               FalconNonlinear.RowCurvatureReachesTheEquilibriumWhereTheLinearisedBudgetStalls
               FalconNonlinear.AnImpossibleBudgetIsReportedInfeasible
               FalconNonlinear.DynamicsCurvatureReachesTheEquilibriumWhereTheLinearisedDynamicsStall)
wolf_unit_test(test_space_games wolf_runner)
wolf_unit_test(test_disturbance wolf_sim wolf_dynamics)
wolf_unit_test(test_model_error wolf_sim wolf_dynamics)
wolf_unit_test(test_tightening wolf_tube wolf_games wolf_sim)
wolf_unit_test(test_sliding_mode wolf_tube wolf_sim wolf_dynamics)
wolf_unit_test(test_tube_model wolf_tube wolf_games)
wolf_unit_test(test_summarize wolf_runner)
wolf_unit_test(test_smooth wolf_game)
wolf_unit_test(test_attitude_bound wolf_tube wolf_sim wolf_dynamics)
wolf_unit_test(test_game_plugins wolf_games)
wolf_unit_test(test_receding_horizon_planner wolf_mpc)
wolf_unit_test(test_output_schema wolf_runner)
