# A consumer of the installed CMake package sat (cmake --install of the checkout):
#   cmake -S examples/find_package -B build -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.20)
project(sat_example_find_package LANGUAGES C)

find_package(sat 0.3 CONFIG REQUIRED)

add_executable(sat_example ../sat_example.c)
target_link_libraries(sat_example PRIVATE sat::eps) # sat::eps links sat::sat
