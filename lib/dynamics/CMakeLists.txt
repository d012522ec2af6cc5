add_library(wolf_dynamics
  src/layout.cpp
  src/model.cpp
  src/mrp.cpp
  src/chief_orbit.cpp
  src/relative_orbit_model.cpp
  src/attitude_model.cpp
  src/stacked_model.cpp
  src/spacecraft_model.cpp
  src/linear_model.cpp
  src/augmented_model.cpp
  src/rk4.cpp)
target_include_directories(wolf_dynamics PUBLIC include)
target_link_libraries(wolf_dynamics PUBLIC wolf_core)
