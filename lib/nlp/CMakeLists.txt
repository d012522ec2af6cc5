# The only target that includes Ipopt.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(wolf_nlp src/ipopt_solver.cpp src/ma27_ldl.cpp src/sparse_ldl.cpp)
target_include_directories(wolf_nlp PUBLIC include)
target_link_libraries(wolf_nlp PUBLIC wolf_core PRIVATE PkgConfig::IPOPT)
