# A program of its own against an installed osclab:
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=/path/to/osclab/prefix
#   cmake --build build-example && build-example/fr3_track fr3_track.csv
# Any flags of your own (-DNDEBUG, -O3, C++20) are fine: osclab's headers include no Simbody.
cmake_minimum_required(VERSION 3.25)
project(osclab_example_fr3 LANGUAGES CXX)

find_package(osclab 0.1 REQUIRED CONFIG)

add_executable(fr3_track fr3_track.cpp)
target_link_libraries(fr3_track PRIVATE osclab::osclab)

# Khatib's quantities from a model file, without a session (<osclab/model/OpSpaceData.h>).
add_executable(quantities quantities.cpp)
target_link_libraries(quantities PRIVATE osclab::osclab osclab::model)
