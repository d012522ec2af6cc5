# Benchmarks are built with the suite but run by hand (see docs/results.md, "Performance").
find_package(benchmark REQUIRED)
add_executable(bench_truth_propagation bench_truth_propagation.cpp)
target_link_libraries(bench_truth_propagation PRIVATE wolf_sim wolf_dynamics benchmark::benchmark)
add_executable(bench_falcon bench_falcon.cpp)
target_link_libraries(bench_falcon PRIVATE wolf_falcon wolf_games benchmark::benchmark)
add_executable(bench_wolf bench_wolf.cpp)
target_link_libraries(bench_wolf PRIVATE wolf_runner benchmark::benchmark)
target_compile_definitions(bench_wolf PRIVATE WOLF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
