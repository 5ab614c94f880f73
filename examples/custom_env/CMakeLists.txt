# A user's own environment with Leave No Trace, built against the installed
# lnt package: cmake -S . -B build -DCMAKE_PREFIX_PATH=<lnt prefix>
# - corridor: the library alone, one run of a config (lnt::lnt);
# - corridor-lnt: the whole lnt command line with the corridor registered (lnt::cli);
# - corridor-deploy: a trained corridor policy and its abort test outside training (lnt::lnt);
# - corridor_plugin: the corridor for the installed lnt itself, `lnt --plugin` (lnt::plugin).
cmake_minimum_required(VERSION 3.18)
project(lnt_custom_env CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(lnt REQUIRED)
add_executable(corridor corridor.cpp)
target_link_libraries(corridor PRIVATE lnt::lnt)
add_executable(corridor-lnt corridor_lnt.cpp)
target_link_libraries(corridor-lnt PRIVATE lnt::cli)
add_executable(corridor-deploy corridor_deploy.cpp)
target_link_libraries(corridor-deploy PRIVATE lnt::lnt)
add_library(corridor_plugin MODULE corridor_plugin.cpp)
target_link_libraries(corridor_plugin PRIVATE lnt::plugin)
