# An out-of-tree LinkFEM plug-in. Build against an installed LinkFEM:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/linkfem/is/installed
#   cmake --build build
# then load build/libmohr_coulomb.so from a deck with `Plugin "..."`.
cmake_minimum_required(VERSION 3.20)
project(MohrCoulombPlugin LANGUAGES CXX)

find_package(LinkFEM REQUIRED)

# MODULE: a library that is only ever dlopen()ed, never linked to.
add_library(mohr_coulomb MODULE mohr_coulomb.cpp)
target_link_libraries(mohr_coulomb PRIVATE LinkFEM::linkfem)
