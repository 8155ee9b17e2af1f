# The Python module (docs/python.md): osclab/_osclab*.so beside osclab/__init__.py in
# build/python/, for Debian's /usr/bin/python3 (the interpreter apt's python3-* packages serve).
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
find_package(pybind11 2.10 REQUIRED CONFIG)

# One file per area, as Pinocchio's bindings/python (NO_EXTRAS: osclab's own -O2, no LTO).
pybind11_add_module(osclab_python MODULE NO_EXTRAS
    bindings/module.cpp bindings/errors.cpp bindings/model.cpp bindings/trajectory.cpp
    bindings/session.cpp bindings/force.cpp bindings/controller.cpp bindings/sweep.cpp bindings/view.cpp
    bindings/cli.cpp)
# osclab_cli: the programs' command lines, which run here when a program hands one with a Python
# controller module to Python (apps/PythonHandOff.h).
target_link_libraries(osclab_python PRIVATE osclab_cli osclab_view osclab_sweep osclab_shell
    osclab_session osclab_model osclab_trajectory osclab_warnings)
# pybind11 2.10's Eigen caster trips GCC 12's -Wmaybe-uninitialized (a false positive in
# pybind11/eigen/matrix.h, loading a fixed-size matrix).
target_compile_options(osclab_python PRIVATE -Wno-maybe-uninitialized)
set(OSCLAB_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
set_target_properties(osclab_python PROPERTIES OUTPUT_NAME _osclab
    LIBRARY_OUTPUT_DIRECTORY ${OSCLAB_PYTHON_DIR}/osclab)
# The pure-Python part, copied beside the module at every build.
add_custom_command(TARGET osclab_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
            ${CMAKE_CURRENT_SOURCE_DIR}/osclab/__init__.py ${OSCLAB_PYTHON_DIR}/osclab/__init__.py
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
            ${CMAKE_CURRENT_SOURCE_DIR}/osclab/_controllers.py
            ${OSCLAB_PYTHON_DIR}/osclab/_controllers.py
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
            ${CMAKE_CURRENT_SOURCE_DIR}/osclab/__main__.py ${OSCLAB_PYTHON_DIR}/osclab/__main__.py
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
            ${CMAKE_CURRENT_SOURCE_DIR}/osclab/lab4.py ${OSCLAB_PYTHON_DIR}/osclab/lab4.py)

# Installed under OSCLAB_PYTHON_INSTALL_DIR (the top CMakeLists.txt: the prefix's Debian-style
# site directory; for another prefix name it in PYTHONPATH or in a .pth file, docs/python.md
# "Installed"). The module finds
# libosclab_data.so and libosclab_cvode.so in the prefix's library folder, wherever it is moved.
file(RELATIVE_PATH python_to_lib ${CMAKE_INSTALL_PREFIX}/${OSCLAB_PYTHON_INSTALL_DIR}/osclab
    ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(osclab_python PROPERTIES INSTALL_RPATH "$ORIGIN/${python_to_lib}")
install(TARGETS osclab_python LIBRARY DESTINATION ${OSCLAB_PYTHON_INSTALL_DIR}/osclab)
install(FILES osclab/__init__.py osclab/__main__.py osclab/_controllers.py osclab/lab4.py
    DESTINATION ${OSCLAB_PYTHON_INSTALL_DIR}/osclab)
