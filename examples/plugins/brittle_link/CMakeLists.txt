# BrittleLink, the plug-in of docs/writing-a-material.md, built against an
# installed LinkFEM:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/linkfem/is/installed
#   cmake --build build
cmake_minimum_required(VERSION 3.20)
project(BrittleLink LANGUAGES CXX)
find_package(LinkFEM REQUIRED)
add_library(brittle_link MODULE brittle_link.cpp)
target_link_libraries(brittle_link PRIVATE LinkFEM::linkfem)
