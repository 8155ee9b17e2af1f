add_executable(osclab osclab.cpp Inspect.cpp Plan.cpp ShellCommand.cpp)
target_link_libraries(osclab PRIVATE osclab_model osclab_trajectory osclab_shell osclab_warnings)

add_executable(study_lab4 study_lab4.cpp)
target_link_libraries(study_lab4 PRIVATE osclab_study osclab_warnings)
