add_executable(osclab osclab.cpp Inspect.cpp)
target_link_libraries(osclab PRIVATE osclab_model osclab_warnings)
