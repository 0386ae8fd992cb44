# A C++ program that embeds the engine through the installed CMake package (ctest install.prefix):
#   cmake -S tests/install/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=PREFIX && cmake --build /tmp/consumer
cmake_minimum_required(VERSION 3.20)
project(sccflow_consumer LANGUAGES C CXX)
find_package(sccflow 0.1 REQUIRED)
add_executable(falling_column main.cpp)
target_link_libraries(falling_column PRIVATE scc::engine)
