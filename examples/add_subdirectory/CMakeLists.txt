# A consumer that builds the library from a copy of the checkout in its own tree:
#   cmake -S examples/add_subdirectory -B build [-DSAT_SOURCE_DIR=<checkout>]
# lib/ works on its own (sat::sat); firmware/ after it adds sat::eps. Adding the checkout's top
# level instead, add_subdirectory(${SAT_SOURCE_DIR} sat), gives the same two targets.
cmake_minimum_required(VERSION 3.20)
project(sat_example_add_subdirectory LANGUAGES C)

set(SAT_SOURCE_DIR "${CMAKE_CURRENT_LIST_DIR}/../.." CACHE PATH "The SAT ECU library's checkout")
add_subdirectory(${SAT_SOURCE_DIR}/lib sat)
add_subdirectory(${SAT_SOURCE_DIR}/firmware sat_eps)

add_executable(sat_example ../sat_example.c)
target_link_libraries(sat_example PRIVATE sat::eps)
