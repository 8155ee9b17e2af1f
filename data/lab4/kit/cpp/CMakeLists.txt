# Lab 4: your controllers as an osclab plugin (README.md).
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/osclab/prefix && cmake --build build
cmake_minimum_required(VERSION 3.25)
project(lab4 LANGUAGES CXX)

find_package(osclab 0.1 REQUIRED CONFIG)

# A MODULE: osclab loads it at run time (--controllers build/liblab4.so), never links it.
add_library(lab4 MODULE lab4.cpp)
target_compile_features(lab4 PRIVATE cxx_std_17)
target_link_libraries(lab4 PRIVATE osclab::control)
set_target_properties(lab4 PROPERTIES PREFIX "lib")
