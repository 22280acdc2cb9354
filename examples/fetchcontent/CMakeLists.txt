# A consumer that fetches the checkout at configure time:
#   cmake -S examples/fetchcontent -B build [-DSAT_SOURCE_DIR=<checkout>]
# A release would be fetched by URL <archive> URL_HASH SHA256=<hash>; here it is the local
# checkout (SOURCE_DIR: nothing is downloaded). As part of this project the checkout builds
# sat::sat and sat::eps only: no tests, no eps-sim, no install rules, no -Werror.
cmake_minimum_required(VERSION 3.20)
project(sat_example_fetchcontent LANGUAGES C)

include(FetchContent)
set(SAT_SOURCE_DIR "${CMAKE_CURRENT_LIST_DIR}/../.." CACHE PATH "The SAT ECU library's checkout")
FetchContent_Declare(sat SOURCE_DIR ${SAT_SOURCE_DIR})
FetchContent_MakeAvailable(sat)

add_executable(sat_example ../sat_example.c)
target_link_libraries(sat_example PRIVATE sat::eps)
