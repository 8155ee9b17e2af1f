# Google Benchmark programs; run from a Release build (bench/run, docs/performance.md).
add_executable(bench_model bench_model.cpp)
target_link_libraries(bench_model PRIVATE osclab_model osclab_warnings benchmark::benchmark)

# The peers, Orocos KDL and MuJoCo: optional, used here only (and in the cross-check test).
# (Debian's mujoco CMake config names a missing qhull include directory, so the library and
# header are found directly.)
if(OSCLAB_BUILD_PEERS)
    find_package(orocos_kdl QUIET)
    find_library(MUJOCO_LIBRARY mujoco)
    find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
endif()
if(OSCLAB_BUILD_PEERS AND orocos_kdl_FOUND AND MUJOCO_LIBRARY AND MUJOCO_INCLUDE_DIR)
    add_library(osclab_peers STATIC peers/OpSpaceSet.cpp peers/KdlArm.cpp peers/MujocoArm.cpp)
    target_include_directories(osclab_peers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
        ${orocos_kdl_INCLUDE_DIRS} ${MUJOCO_INCLUDE_DIR})
    target_link_libraries(osclab_peers PUBLIC osclab_model ${orocos_kdl_LIBRARIES} ${MUJOCO_LIBRARY}
        PRIVATE osclab_warnings)
    add_executable(check_peers check_peers.cpp)
    target_link_libraries(check_peers PRIVATE osclab_peers osclab_warnings)
    add_executable(bench_peers bench_peers.cpp)
    target_link_libraries(bench_peers PRIVATE osclab_peers osclab_control osclab_warnings
        benchmark::benchmark)
    add_executable(sim_speed sim_speed.cpp)
    target_link_libraries(sim_speed PRIVATE osclab_peers osclab_study osclab_warnings)
    set(OSCLAB_HAVE_PEERS ON PARENT_SCOPE)
else()
    message(STATUS "OSCLAB_BUILD_PEERS is off, or Orocos KDL or MuJoCo not found: the peer "
        "benchmarks are not built")
endif()

# A controller of one's own against the built-in law (bench_controllers.cpp): the lab's track as
# the test plugin (tests/control/plugin), built here as a library of its own.
add_library(bench_track_plugin MODULE ${PROJECT_SOURCE_DIR}/tests/control/plugin/lab_plugin.cpp)
target_include_directories(bench_track_plugin PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_track_plugin PRIVATE osclab_control osclab_warnings)
add_executable(bench_controllers bench_controllers.cpp)
target_link_libraries(bench_controllers PRIVATE osclab_session osclab_warnings benchmark::benchmark)
target_compile_definitions(bench_controllers PRIVATE
    OSCLAB_TEST_PLUGIN="$<TARGET_FILE:bench_track_plugin>")
add_dependencies(bench_controllers bench_track_plugin)

# The force task's laws per tick (bench_force.cpp).
add_executable(bench_force bench_force.cpp)
target_link_libraries(bench_force PRIVATE osclab_session osclab_warnings benchmark::benchmark)
