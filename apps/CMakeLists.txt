# libedit (BSD, Debian libedit-dev): line editing for the shell on a terminal (apps/Terminal.cpp).
find_library(OSCLAB_EDIT_LIBRARY edit REQUIRED)
find_path(OSCLAB_EDIT_INCLUDE_DIR editline/readline.h REQUIRED)

add_executable(osclab osclab.cpp ExportUrdf.cpp Inspect.cpp Plan.cpp Plot.cpp Rerun.cpp
    ShellCommand.cpp Sweep.cpp Terminal.cpp View.cpp)
target_include_directories(osclab PRIVATE ${OSCLAB_EDIT_INCLUDE_DIR})
target_link_libraries(osclab PRIVATE osclab_model osclab_trajectory osclab_shell osclab_study osclab_sweep osclab_view
    ${OSCLAB_EDIT_LIBRARY} osclab_warnings)
# Each subcommand file is a program of its own (its Options, usage and parser in an anonymous
# namespace): compiled one by one, not in a unity batch.
set_target_properties(osclab PROPERTIES UNITY_BUILD OFF)
# With the Python module the libraries, and the precompiled header this program shares with
# them, are position-independent code: its files are compiled the same way (-fPIC, not the
# executables' -fPIE) to use that header.
if(CMAKE_POSITION_INDEPENDENT_CODE)
    set_target_properties(osclab PROPERTIES POSITION_INDEPENDENT_CODE OFF)
    target_compile_options(osclab PRIVATE -fPIC)
endif()

# The five study programs: one table of programs (StudyPrograms.cpp, compiled once) and one main
# (study_main.cpp) built under each program's name.
add_library(osclab_study_programs OBJECT StudyPrograms.cpp)
target_link_libraries(osclab_study_programs PRIVATE osclab_study osclab_warnings)
foreach(study lab4 integrators singularity redundancy robustness force)
    add_executable(study_${study} study_main.cpp $<TARGET_OBJECTS:osclab_study_programs>)
    target_compile_definitions(study_${study} PRIVATE OSCLAB_STUDY="study_${study}")
    target_link_libraries(study_${study} PRIVATE osclab_study osclab_warnings)
endforeach()

foreach(t osclab osclab_study_programs)
    osclab_use_pch(${t})
endforeach()
