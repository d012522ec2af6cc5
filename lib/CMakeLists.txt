# One target per folder; dependencies point one way:
#   core <- dynamics <- sim, io <- runner
add_subdirectory(core)
add_subdirectory(dynamics)
add_subdirectory(sim)
add_subdirectory(io)
add_subdirectory(nlp)
add_subdirectory(game)
add_subdirectory(falcon)
add_subdirectory(tube)
add_subdirectory(runner)
