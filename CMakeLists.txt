cmake_minimum_required(VERSION 3.25)
project(osclab VERSION 0.1.0 LANGUAGES CXX)

# C++17, not 20: Debian's Simbody 3.7 headers do not compile as C++20 (its index types declare
# operator==(int) etc. plus operator int(), and C++20's rewritten candidates make every
# index == index comparison inside Simbody.h ambiguous: ContactGeometry.h, ContactSurface.h).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Debian's Simbody 3.7 is built without NDEBUG; its headers compiled with -DNDEBUG give a
# different class layout and crash in realizeTopology. osclab's own targets are therefore
# optimized (-O2 in Release and RelWithDebInfo) with NDEBUG undefined (src/model/Simbody.h
# refuses to compile otherwise). Set on the targets (osclab_build, which every osclab target
# takes through osclab_warnings), not forced into the cache: a project that adds osclab with
# add_subdirectory keeps its own flags for its own targets. Eigen's own index and size checks,
# which NDEBUG would have turned off, are turned off by EIGEN_NO_DEBUG in the optimized builds
# (they cost 5 % of the per-tick model; the Debug and sanitizer builds keep them).
add_library(osclab_build INTERFACE)
target_compile_options(osclab_build INTERFACE
    $<$<CONFIG:Release>:-O2> $<$<CONFIG:RelWithDebInfo>:-O2 -g> -UNDEBUG)
target_compile_definitions(osclab_build INTERFACE
    $<$<AND:$<CONFIG:Release,RelWithDebInfo>,$<NOT:$<BOOL:${OSCLAB_SANITIZE}>>>:EIGEN_NO_DEBUG>)

find_package(Simbody 3.7 REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(muparser REQUIRED CONFIG)  # the sweep's formula parameters (libmuparser-dev)
find_package(urdfdom REQUIRED CONFIG)  # URDF models (liburdfdom-dev)
find_package(X11 REQUIRED)  # the live view checks the display before Simbody's Visualizer

# The sanitizer build (scripts/sanitize.sh): AddressSanitizer and UndefinedBehaviorSanitizer on
# osclab's code (Simbody, SUNDIALS and yaml-cpp are Debian's, not instrumented), any report fatal.
option(OSCLAB_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(OSCLAB_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
        -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()

# Unity builds (README, "Build times"): each target's sources are compiled in batches of eight
# per translation unit, so the Eigen, Simbody and GoogleTest templates they share are
# instantiated and optimized once per batch instead of once per file. OFF gives one object per
# source file (a faster rebuild after editing one file, and a check that every file includes what
# it uses).
option(OSCLAB_UNITY_BUILD "Compile each target's sources in batches of eight (unity build)" ON)
if(OSCLAB_UNITY_BUILD)
    set(CMAKE_UNITY_BUILD ON)
    set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

add_library(osclab_warnings INTERFACE)
target_compile_options(osclab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
    -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion)
target_link_libraries(osclab_warnings INTERFACE osclab_build)

enable_testing()
include(GNUInstallDirs)

# The Python module (python/, docs/python.md) and controller plugins (control/ControllerPlugin.h)
# link the static libraries into shared objects: they are compiled as position-independent code.
option(OSCLAB_BUILD_PYTHON "Build the Python module (pybind11, for /usr/bin/python3)"
    ${PROJECT_IS_TOP_LEVEL})
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Where cmake --install puts the osclab Python package, relative to the prefix: the prefix's
# Debian-style site directory (/usr/lib/python3/dist-packages for the prefix /usr, which Debian's
# python3 reads). The library finds it there (model/DataDirectory.cpp).
set(OSCLAB_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where cmake --install puts the osclab Python package, relative to the prefix")

add_subdirectory(src)
add_subdirectory(apps)
if(OSCLAB_BUILD_PYTHON)
    add_subdirectory(python)
endif()
include(cmake/OsclabPackage.cmake)  # install(), osclabConfig.cmake, osclab::osclab

# The optional parts (a library user who only wants the API needs none of them): the benchmarks
# (Google Benchmark) and their peers (Orocos KDL, MuJoCo), the tests (GoogleTest), and within the
# tests the ones that need a browser (Chromium) or a loopback Slurm cluster.
option(OSCLAB_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(OSCLAB_BUILD_PEERS "Build the Orocos KDL and MuJoCo peers (benchmarks, cross-checks)" ON)
option(OSCLAB_TEST_BROWSER "Run the tests that draw pages in Chromium" ON)
option(OSCLAB_TEST_CLUSTER "Run the tests that start a loopback Slurm cluster" ON)
if(OSCLAB_BUILD_BENCH)
    find_package(benchmark REQUIRED)
    add_subdirectory(bench)
endif()

option(OSCLAB_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
if(OSCLAB_BUILD_TESTS)
    find_package(GTest REQUIRED)
    add_subdirectory(tests)
endif()

