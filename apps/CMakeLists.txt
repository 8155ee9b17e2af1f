# libedit (BSD, Debian libedit-dev): line editing for the shell on a terminal (apps/Terminal.cpp).
find_library(OSCLAB_EDIT_LIBRARY edit REQUIRED)
find_path(OSCLAB_EDIT_INCLUDE_DIR editline/readline.h REQUIRED)

add_executable(osclab osclab.cpp ExportUrdf.cpp Inspect.cpp Plan.cpp Plot.cpp Rerun.cpp
    ShellCommand.cpp Sweep.cpp Terminal.cpp View.cpp)
target_include_directories(osclab PRIVATE ${OSCLAB_EDIT_INCLUDE_DIR})
target_link_libraries(osclab PRIVATE osclab_model osclab_trajectory osclab_shell osclab_study osclab_sweep osclab_view
    ${OSCLAB_EDIT_LIBRARY} osclab_warnings)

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

foreach(t osclab study_lab4 study_integrators study_singularity study_redundancy study_robustness)
    osclab_use_pch(${t})
endforeach()
