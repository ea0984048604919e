# A user's project: finds the installed coopmmr package and links it.
cmake_minimum_required(VERSION 3.20)
project(coopmmr_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(coopmmr 0.1 REQUIRED)
add_executable(app main.cpp)
target_link_libraries(app PRIVATE coopmmr::coopmmr)
