# A downstream CMake project: find_package(islets 0.5) in an installed prefix
# (cmake -DCMAKE_PREFIX_PATH=PREFIX), one program linked each way.
cmake_minimum_required(VERSION 3.16)
project(islets_downstream C)
find_package(islets 0.5 REQUIRED)
add_executable(downstream_shared main.c)
target_link_libraries(downstream_shared PRIVATE islets::islets)
add_executable(downstream_static main.c)
target_link_libraries(downstream_static PRIVATE islets::islets_static)
