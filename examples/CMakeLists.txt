# The examples of hot, built against the INSTALLED package (a consumer project: only find_package(hot)).
#   cmake --install build --prefix /tmp/hot
#   cmake -S examples -B /tmp/hot-examples -DCMAKE_PREFIX_PATH=/tmp/hot && cmake --build /tmp/hot-examples
cmake_minimum_required(VERSION 3.22)
project(hot_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(hot REQUIRED)

# Triangulate weighted points and print the `hot stats --json` object.
add_executable(triangulate_stats triangulate_stats.cpp)
target_link_libraries(triangulate_stats PRIVATE hot::cgal)
# Improve the weights of a given mesh (its dual), connectivity kept.
add_executable(mesh_weights mesh_weights.cpp)
target_link_libraries(mesh_weights PRIVATE hot::optimize)
# HOT-optimise the unit disk.
add_executable(optimize_disk optimize_disk.cpp)
target_link_libraries(optimize_disk PRIVATE hot::optimize)
foreach(t triangulate_stats mesh_weights optimize_disk)
  target_compile_options(${t} PRIVATE -Wall -Wextra)
endforeach()
