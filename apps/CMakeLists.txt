add_executable(osclab osclab.cpp Inspect.cpp Plan.cpp ShellCommand.cpp)
target_link_libraries(osclab PRIVATE osclab_model osclab_trajectory osclab_shell osclab_warnings)
