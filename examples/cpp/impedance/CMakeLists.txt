# A controller plugin against an installed osclab (docs/controllers.md):
#   cmake -S examples/cpp/impedance -B build-impedance -DCMAKE_PREFIX_PATH=/path/to/osclab/prefix
#   cmake --build build-impedance
#   osclab run examples/cpp/impedance/impedance.osc --model fr3.urdf \
#       --controllers build-impedance/libimpedance.so
cmake_minimum_required(VERSION 3.25)
project(osclab_example_impedance LANGUAGES CXX)

find_package(osclab 0.1 REQUIRED CONFIG)

# A MODULE: loaded by osclab at run time (dlopen), never linked into a program.
add_library(impedance MODULE impedance.cpp)
target_link_libraries(impedance PRIVATE osclab::control)
set_target_properties(impedance PROPERTIES PREFIX "lib")
