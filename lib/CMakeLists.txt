# One target per folder; dependencies point one way:
#   core <- io (file formats), dynamics <- sim, game <- falcon, tube
#   game, sim, io <- games (one folder per game) <- scenario <- runner
#   falcon <- mpc (the receding-horizon planner) <- runner
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(dynamics)
add_subdirectory(sim)
add_subdirectory(nlp)
add_subdirectory(game)
add_subdirectory(falcon)
add_subdirectory(tube)
add_subdirectory(mpc)
add_subdirectory(games)
add_subdirectory(scenario)
add_subdirectory(runner)
