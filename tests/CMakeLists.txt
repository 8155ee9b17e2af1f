include(GoogleTest)

# One test program; files mirror src/ (tests/model/test_X.cpp tests src/model/X.cpp).
add_executable(osclab_tests
    contact/test_ForceSensor.cpp
    contact/test_PlantContact.cpp
    contact/test_Scene.cpp
    model/test_ChainStructure.cpp
    model/test_InverseKinematics.cpp
    model/test_Kinematics.cpp
    model/test_ModelFile.cpp
    model/test_OperationalSpace.cpp
    model/test_ModelPerturbation.cpp
    model/test_Plant.cpp
    model/test_PumaInverseKinematics.cpp
    model/test_RealizedInertia.cpp
    model/test_Singularity.cpp
    model/test_Triangular.cpp
    model/test_UrdfExport.cpp
    model/test_UrdfModel.cpp
    trajectory/test_Orientation.cpp
    trajectory/test_CubicSpline.cpp
    trajectory/test_PoseInput.cpp
    control/test_Controllers.cpp
    control/test_ForceStability.cpp
    control/test_MotionForce.cpp
    control/test_NullSpace.cpp
    control/test_UserController.cpp
    control/test_PoseLaws.cpp
    control/test_ControllerPlugins.cpp
    control/test_TaskHierarchy.cpp
    control/test_SampledDamping.cpp
    sweep/test_Sweep.cpp
    sweep/test_SweepFailures.cpp
    io/test_Files.cpp
    apps/test_ExitCodes.cpp
    apps/test_NoShell.cpp
    apps/test_Terminal.cpp
    control/test_OperationalLaws.cpp
    simulation/test_CvodeStepper.cpp
    simulation/test_Divergence.cpp
    simulation/test_Rk4Stepper.cpp
    simulation/test_Dopri5Stepper.cpp
    simulation/test_Simulation.cpp
    session/test_Session.cpp
    session/test_SessionForce.cpp
    shell/test_Shell.cpp
    shell/test_ShellBadInput.cpp
    shell/test_Rerun.cpp
    shell/test_LivePlot.cpp
    apps/test_inspect.cpp
    apps/test_plan.cpp
    apps/test_shell_command.cpp
    apps/test_view_command.cpp
    view/test_ArmView.cpp
    view/test_LiveView.cpp
    view/test_ViewerPage.cpp
    study/test_Report.cpp
)
target_include_directories(osclab_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The test plugins (tests/control/plugin/): the lab's track on the public interface as a plugin
# library, under names of its own and, for --replace, under the built-ins'.
foreach(variant plugin replace)
    add_library(osclab_test_${variant} MODULE control/plugin/lab_plugin.cpp)
    target_include_directories(osclab_test_${variant} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(osclab_test_${variant} PRIVATE osclab_control osclab_warnings)
    set_target_properties(osclab_test_${variant} PROPERTIES PREFIX "lib"
        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins)
endforeach()
target_compile_definitions(osclab_test_replace PRIVATE OSCLAB_TEST_REPLACE)
# examples/cpp/impedance built in the tree too (the package test builds it against the install).
add_library(osclab_example_impedance MODULE ${PROJECT_SOURCE_DIR}/examples/cpp/impedance/impedance.cpp)
target_link_libraries(osclab_example_impedance PRIVATE osclab_control)
set_target_properties(osclab_example_impedance PROPERTIES PREFIX "lib" OUTPUT_NAME impedance
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins)
add_dependencies(osclab_tests osclab_test_plugin osclab_test_replace osclab_example_impedance)
target_compile_definitions(osclab_tests PRIVATE
    OSCLAB_TEST_PLUGIN="${CMAKE_CURRENT_BINARY_DIR}/plugins/libosclab_test_plugin.so"
    OSCLAB_TEST_REPLACE_PLUGIN="${CMAKE_CURRENT_BINARY_DIR}/plugins/libosclab_test_replace.so"
    OSCLAB_DATA_LIBRARY="$<TARGET_FILE:osclab_data>")
if(OSCLAB_PCH)
    target_precompile_headers(osclab_tests PRIVATE "${PROJECT_SOURCE_DIR}/src/model/Simbody.h"
        <Eigen/Dense>)
endif()
target_link_libraries(osclab_tests PRIVATE osclab_model osclab_trajectory osclab_control
    osclab_simulation osclab_shell osclab_study osclab_sweep osclab_view
    osclab_warnings GTest::gtest_main)
target_compile_definitions(osclab_tests PRIVATE
    OSCLAB_BINARY="$<TARGET_FILE:osclab>"
    OSCLAB_APPS_DIR="$<TARGET_FILE_DIR:osclab>"
    OSCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    $<$<CONFIG:Release>:OSCLAB_RELEASE_BUILD>
    $<$<NOT:$<BOOL:${OSCLAB_TEST_BROWSER}>>:OSCLAB_NO_BROWSER_TESTS>
    $<$<NOT:$<BOOL:${OSCLAB_TEST_CLUSTER}>>:OSCLAB_NO_CLUSTER_TESTS>)
add_dependencies(osclab_tests osclab study_lab4 study_integrators study_singularity study_redundancy
    study_robustness study_force)
# Case names come from the tables (NO_PRETTY_VALUES keeps them, without gtest's byte dumps).
gtest_discover_tests(osclab_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)

# Allocation counting replaces the global operator new: its own program (not in the sanitizer
# build, where AddressSanitizer owns operator new).
if(NOT OSCLAB_SANITIZE)
    add_executable(osclab_allocation_tests simulation/test_Allocations.cpp)
    target_include_directories(osclab_allocation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(osclab_allocation_tests PRIVATE osclab_simulation osclab_warnings
        GTest::gtest_main)
    gtest_discover_tests(osclab_allocation_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
endif()

# Each study runs once for all its checks: one program for the five (compiled together, their
# GoogleTest and Eigen templates once), run once per study, each registered as one ctest test
# that runs its own tests only (each study is a function-local static, made on first use).
set(OSCLAB_STUDIES Lab4Study IntegratorStudy SingularityStudy RedundancyStudy RobustnessStudy
    ForceStudy)
list(TRANSFORM OSCLAB_STUDIES PREPEND study/test_ OUTPUT_VARIABLE study_test_sources)
list(TRANSFORM study_test_sources APPEND .cpp)
add_executable(osclab_study_tests ${study_test_sources})
target_include_directories(osclab_study_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(osclab_study_tests PRIVATE osclab_study osclab_warnings GTest::gtest_main)
target_compile_definitions(osclab_study_tests PRIVATE OSCLAB_BINARY="$<TARGET_FILE:osclab>"
    OSCLAB_TEST_PLUGIN="${CMAKE_CURRENT_BINARY_DIR}/plugins/libosclab_test_plugin.so")
add_dependencies(osclab_study_tests osclab_test_plugin)
foreach(study ${OSCLAB_STUDIES})
    add_test(NAME ${study}.ReducedStudy COMMAND osclab_study_tests --gtest_filter=${study}.*)
endforeach()
# study_singularity with a controller of one's own: a run of the study of its own.
add_test(NAME SingularityStudy.OwnController
    COMMAND osclab_study_tests --gtest_filter=SingularityStudyOwnController.*)

# Cross-checks against Orocos KDL and MuJoCo, when the bench found them (bench/CMakeLists.txt).
if(TARGET osclab_peers)
    add_executable(osclab_peer_tests peers/test_Peers.cpp)
    target_include_directories(osclab_peer_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(osclab_peer_tests PRIVATE osclab_peers osclab_warnings GTest::gtest_main)
    gtest_discover_tests(osclab_peer_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
endif()

# The fuzzer of the front doors (tests/fuzz/Fuzz.cpp): a bounded budget in the suite, shards of
# the shell door in parallel; `osclab_fuzz shell --cases 10000` runs the full campaign.
add_executable(osclab_fuzz fuzz/Fuzz.cpp)
target_include_directories(osclab_fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(osclab_fuzz PRIVATE osclab_shell osclab_model osclab_sweep osclab_warnings)
add_dependencies(osclab_fuzz osclab)
foreach(shard 0 1 2 3)
    math(EXPR first "${shard} * 750")
    add_test(NAME Fuzz.ShellScripts.${shard}
        COMMAND osclab_fuzz shell --cases 750 --first ${first} --seed 13
                --binary $<TARGET_FILE:osclab> --every 25)
endforeach()
add_test(NAME Fuzz.ModelFiles
    COMMAND osclab_fuzz model --cases 5000 --seed 13 --binary $<TARGET_FILE:osclab> --every 50)
add_test(NAME Fuzz.UrdfFiles COMMAND osclab_fuzz urdf --cases 3000 --seed 13)
add_test(NAME Fuzz.SweepSpecs COMMAND osclab_fuzz spec --cases 3000 --seed 13)
add_test(NAME Fuzz.SceneFiles COMMAND osclab_fuzz scene --cases 500 --seed 13)
add_test(NAME Fuzz.Sidecars COMMAND osclab_fuzz sidecar --cases 1000 --seed 13)
if(OSCLAB_BUILD_PYTHON)
    add_test(NAME Fuzz.PythonCalls
        COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_python.py --cases 3000
                --seed 13)
    set_tests_properties(Fuzz.PythonCalls PROPERTIES TIMEOUT 600
        ENVIRONMENT "PYTHONPATH=${OSCLAB_PYTHON_DIR}")
endif()
add_test(NAME Fuzz.WriteFailures
    COMMAND osclab_fuzz write --cases 100 --seed 13 --binary $<TARGET_FILE:osclab>)

# The installed package: install, find_package from examples/cpp with a user's flags, relocate,
# and the API's gather file byte-identical to the shell's (tests/package/test_package.sh).
add_test(NAME package.install_find_package_example
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/test_package.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR})
set_tests_properties(package.install_find_package_example PROPERTIES TIMEOUT 600)

# The Python module's tests (tests/python, pytest on Debian's /usr/bin/python3), against the
# built module and the osclab program: one ctest test per file, so that they run in parallel.
if(OSCLAB_BUILD_PYTHON)
    file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
    foreach(file ${python_tests})
        get_filename_component(area ${file} NAME_WE)
        string(REPLACE "test_" "" area ${area})
        add_test(NAME python.${area}
            COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider -s ${file})
        set_tests_properties(python.${area} PROPERTIES TIMEOUT 600
            ENVIRONMENT "PYTHONPATH=${OSCLAB_PYTHON_DIR};OSCLAB_BINARY=$<TARGET_FILE:osclab>;OSCLAB_PLUGINS=${CMAKE_CURRENT_BINARY_DIR}/plugins;OSCLAB_TEST_CLUSTER=$<BOOL:${OSCLAB_TEST_CLUSTER}>")
    endforeach()
    add_dependencies(osclab_tests osclab_python)
endif()
