cmake_minimum_required(VERSION 3.20)
project(LinkFEM VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(LINKFEM_NATIVE "Optimise for this machine's CPU (-march=native)" ON)
option(LINKFEM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(LINKFEM_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-maybe-uninitialized)
if(LINKFEM_NATIVE AND CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-march=native)
endif()
if(LINKFEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET petsc)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-openmpi)
find_package(ZLIB REQUIRED)  # compressed VTK output

# Rooms of the core. Each is an OBJECT library so that tests of one room do not
# need the others to compile; all of them together form liblinkfem.so (a shared
# library, so self-registering elements and materials are never dropped).
function(linkfem_room name)
  file(GLOB srcs CONFIGURE_DEPENDS ${ARGN})
  list(FILTER srcs EXCLUDE REGEX ".*/main\\.cpp$")
  add_library(${name} OBJECT ${srcs})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:include/linkfem>)
  target_link_libraries(${name} PUBLIC Eigen3::Eigen PkgConfig::PETSC MPI::MPI_CXX PkgConfig::HDF5 ZLIB::ZLIB)
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${METIS_INCLUDE_DIR}>)
endfunction()

linkfem_room(lf_util src/util/*.cpp src/deck/*.cpp)
linkfem_room(lf_packing src/packing/*.cpp)
target_link_libraries(lf_packing PUBLIC lf_util)
# The generator's force loop takes a square root per neighbour; without errno
# the compiler inlines it instead of guarding every call for negative input.
target_compile_options(lf_packing PRIVATE -fno-math-errno)
linkfem_room(lf_core src/registry/*.cpp src/model/*.cpp src/fem/*.cpp src/analysis/*.cpp
             src/output/*.cpp src/results/*.cpp src/app/*.cpp elements/*.cpp materials/*.cpp)
target_link_libraries(lf_core PUBLIC lf_util lf_packing)
# Power (radical Voronoi) diagrams for `Links ... geometry power` (Debian voro++-dev).
find_path(VORO_INCLUDE_DIR voro++.hh PATH_SUFFIXES voro++ REQUIRED)
find_library(VORO_LIBRARY voro++ REQUIRED)
target_include_directories(lf_core PRIVATE ${VORO_INCLUDE_DIR})
include(GNUInstallDirs)
# Where the end of a quasi-static run finds scripts/plot_crack.py (crack.png).
target_compile_definitions(lf_core PRIVATE LINKFEM_SOURCE_SCRIPT_DIR="${PROJECT_SOURCE_DIR}/scripts"
                           LINKFEM_INSTALLED_SCRIPT_DIR="${CMAKE_INSTALL_FULL_DATADIR}/linkfem/scripts")

add_library(linkfem SHARED $<TARGET_OBJECTS:lf_util> $<TARGET_OBJECTS:lf_packing> $<TARGET_OBJECTS:lf_core>)
target_include_directories(linkfem PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/linkfem>)
target_link_libraries(linkfem PUBLIC Eigen3::Eigen PkgConfig::PETSC MPI::MPI_CXX PkgConfig::HDF5
                      ${METIS_LIBRARY} ${CMAKE_DL_LIBS})
target_link_libraries(linkfem PRIVATE ZLIB::ZLIB ${VORO_LIBRARY})
target_compile_definitions(linkfem PUBLIC LINKFEM_VERSION="${PROJECT_VERSION}")
target_compile_definitions(lf_core PUBLIC LINKFEM_VERSION="${PROJECT_VERSION}")
set_target_properties(linkfem PROPERTIES VERSION ${PROJECT_VERSION})

add_executable(linkfem_cli src/main.cpp)
set_target_properties(linkfem_cli PROPERTIES OUTPUT_NAME linkfem)
target_link_libraries(linkfem_cli PRIVATE linkfem)

if(LINKFEM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The installed package: `cmake --install BUILD --prefix P` puts the library,
# the linkfem command, the headers (include paths as in the source tree:
# "materials/link_material.hpp", "registry/plugin_api.hpp") and
# LinkFEMConfig.cmake under P, so that an outside project, e.g. a material
# plug-in, does find_package(LinkFEM) and links LinkFEM::linkfem
# (docs/writing-a-material.md).
include(CMakePackageConfigHelpers)
set(LINKFEM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/LinkFEM)
set(LINKFEM_HDF5_PC hdf5-openmpi)
set_target_properties(linkfem_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS linkfem EXPORT LinkFEMTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS linkfem_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY src/ DESTINATION include/linkfem FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY elements materials DESTINATION include/linkfem FILES_MATCHING PATTERN "*.hpp")
install(PROGRAMS scripts/plot_crack.py scripts/crack_planes.py scripts/h5_to_vtk.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/linkfem/scripts)
install(EXPORT LinkFEMTargets NAMESPACE LinkFEM:: DESTINATION ${LINKFEM_CMAKE_DIR})
configure_package_config_file(cmake/LinkFEMConfig.cmake.in ${PROJECT_BINARY_DIR}/LinkFEMConfig.cmake
                              INSTALL_DESTINATION ${LINKFEM_CMAKE_DIR})
# A plug-in must be built against exactly this version (it is also checked at load time).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/LinkFEMConfigVersion.cmake COMPATIBILITY ExactVersion)
install(FILES ${PROJECT_BINARY_DIR}/LinkFEMConfig.cmake ${PROJECT_BINARY_DIR}/LinkFEMConfigVersion.cmake
        DESTINATION ${LINKFEM_CMAKE_DIR})

# Benchmarks' helpers (not part of the library).
find_package(Threads REQUIRED)
target_link_libraries(linkfem PRIVATE Threads::Threads)  # util/triad.cpp (not exported: plug-ins do not need it)
add_executable(linkfem_stream bench/stream.cpp)
target_link_libraries(linkfem_stream PRIVATE linkfem Threads::Threads)
add_executable(linkfem_bench_vtk bench/bench_vtk.cpp)
target_link_libraries(linkfem_bench_vtk PRIVATE linkfem)
