# libedit (BSD, Debian libedit-dev): line editing for the shell on a terminal (apps/Terminal.cpp).
find_library(OSCLAB_EDIT_LIBRARY edit REQUIRED)
find_path(OSCLAB_EDIT_INCLUDE_DIR editline/readline.h REQUIRED)

# osclab_cli: the programs' command lines (the osclab subcommands and the five study programs),
# a library because the Python module runs them too: a command line with a Python controller
# module is handed to /usr/bin/python3, whose osclab module runs it (PythonHandOff.h).
add_library(osclab_cli STATIC OsclabMain.cpp ExportUrdf.cpp Inspect.cpp Lab4Command.cpp Plan.cpp Plot.cpp
    PythonHandOff.cpp Rerun.cpp ShellCommand.cpp StudyPrograms.cpp Sweep.cpp Terminal.cpp View.cpp)
target_include_directories(osclab_cli PRIVATE ${OSCLAB_EDIT_INCLUDE_DIR}
    PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(osclab_cli PUBLIC osclab_model osclab_trajectory osclab_shell osclab_study
    osclab_sweep osclab_view osclab_lab4 ${OSCLAB_EDIT_LIBRARY} PRIVATE osclab_warnings)
# Each subcommand file is a program of its own (its Options, usage and parser in an anonymous
# namespace): compiled one by one, not in a unity batch.
set_target_properties(osclab_cli PROPERTIES UNITY_BUILD OFF)

add_executable(osclab osclab_main.cpp)
target_link_libraries(osclab PRIVATE osclab_cli osclab_warnings)
set_target_properties(osclab PROPERTIES UNITY_BUILD OFF)

# The five study programs: one main (study_main.cpp) built under each program's name.
foreach(study lab4 integrators singularity redundancy robustness force)
    add_executable(study_${study} study_main.cpp)
    target_compile_definitions(study_${study} PRIVATE OSCLAB_STUDY="study_${study}")
    target_link_libraries(study_${study} PRIVATE osclab_cli osclab_warnings)
endforeach()

osclab_use_pch(osclab_cli)
