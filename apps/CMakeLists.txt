add_executable(osclab osclab.cpp ExportUrdf.cpp Inspect.cpp Plan.cpp Plot.cpp Rerun.cpp
    ShellCommand.cpp Sweep.cpp View.cpp)
target_link_libraries(osclab PRIVATE osclab_model osclab_trajectory osclab_shell osclab_study osclab_sweep osclab_view
    osclab_warnings)

add_executable(study_lab4 study_lab4.cpp)
target_link_libraries(study_lab4 PRIVATE osclab_study osclab_warnings)

add_executable(study_integrators study_integrators.cpp)
target_link_libraries(study_integrators PRIVATE osclab_study osclab_warnings)

add_executable(study_singularity study_singularity.cpp)
target_link_libraries(study_singularity PRIVATE osclab_study osclab_warnings)

add_executable(study_redundancy study_redundancy.cpp)
target_link_libraries(study_redundancy PRIVATE osclab_study osclab_warnings)
add_executable(study_robustness study_robustness.cpp)
target_link_libraries(study_robustness PRIVATE osclab_study osclab_warnings)
