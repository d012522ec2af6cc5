# Each game or constraint type is a plug-in in its own folder
# (include/wolf/games/game_plugin.hpp): <folder>/include/wolf/games/<folder>/plugin.hpp
# declares register_<folder>(PluginRegistry&), <folder>/src/*.cpp implement it.
# Adding one is its folder and its name here.
set(WOLF_GAMES keep_out jamming sun_blocking)

set(game_sources src/game_plugin.cpp src/truth_states.cpp ${CMAKE_CURRENT_BINARY_DIR}/registry.cpp)
set(game_include_dirs include)
set(GAME_INCLUDES "")
set(GAME_REGISTRATIONS "")
foreach(game IN LISTS WOLF_GAMES)
  file(GLOB sources CONFIGURE_DEPENDS ${game}/src/*.cpp)
  list(APPEND game_sources ${sources})
  list(APPEND game_include_dirs ${game}/include)
  string(APPEND GAME_INCLUDES "#include \"wolf/games/${game}/plugin.hpp\"\n")
  string(APPEND GAME_REGISTRATIONS "    register_${game}(registry);\n")
endforeach()
configure_file(src/registry.cpp.in registry.cpp @ONLY)

add_library(wolf_games ${game_sources})
target_include_directories(wolf_games PUBLIC ${game_include_dirs})
target_link_libraries(wolf_games PUBLIC wolf_game wolf_sim wolf_io)
