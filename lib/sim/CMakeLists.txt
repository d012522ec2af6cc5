# The only target that includes SUNDIALS.
add_library(wolf_sim src/control_law.cpp src/truth_simulator.cpp src/sampled_disturbance.cpp src/integrator_config.cpp
                     src/model_error.cpp)
target_include_directories(wolf_sim PUBLIC include)
target_link_libraries(wolf_sim PUBLIC wolf_dynamics wolf_io PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial)
