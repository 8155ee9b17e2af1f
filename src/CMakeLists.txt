# osclab_io: files that are whole (every write checked, replaced only by a complete copy).
add_library(osclab_io io/Files.cpp)
target_include_directories(osclab_io PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/osclab>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# OpenSSL's libcrypto: the SHA-256 of a controller plugin (io::sha256File).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(osclab_io PRIVATE OpenSSL::Crypto osclab_warnings)

# osclab_model: robot description, model files, Simbody plant, operational-space model.
add_library(osclab_model
    contact/ForceSensor.cpp
    contact/PlantContact.cpp
    contact/Scene.cpp
    model/ChainStructure.cpp
    model/Inspection.cpp
    model/InverseKinematics.cpp
    model/Kinematics.cpp
    model/ModelDigest.cpp
    model/ModelFile.cpp
    model/ModelPerturbation.cpp
    model/OperationalSpace.cpp
    model/Plant.cpp
    model/PumaInverseKinematics.cpp
    model/RealizedInertia.cpp
    model/SerialChainDynamics.cpp
    model/Singularity.cpp
    model/UrdfExport.cpp
    model/UrdfModel.cpp
    model/UrdfScan.cpp
)
# osclab_data: where the data (models, experiment scripts) is, in a shared library of its own so
# that an installed osclab finds share/osclab relative to itself (model/DataDirectory.cpp).
file(RELATIVE_PATH OSCLAB_LIB_TO_DATA ${CMAKE_INSTALL_FULL_LIBDIR}
    ${CMAKE_INSTALL_FULL_DATADIR}/osclab)
add_library(osclab_data SHARED model/DataDirectory.cpp)
# ... and where the Python package is (the programs hand a Python controller module to it).
file(RELATIVE_PATH OSCLAB_LIB_TO_PYTHON ${CMAKE_INSTALL_FULL_LIBDIR}
    ${CMAKE_INSTALL_PREFIX}/${OSCLAB_PYTHON_INSTALL_DIR})
target_compile_definitions(osclab_data PRIVATE
    OSCLAB_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data" OSCLAB_LIB_TO_DATA="${OSCLAB_LIB_TO_DATA}"
    OSCLAB_LIB_TO_PYTHON="${OSCLAB_LIB_TO_PYTHON}"
    OSCLAB_BUILD_PYTHON_DIR="${PROJECT_BINARY_DIR}/python"
    OSCLAB_BUILD_PACKAGE_DIR="${PROJECT_BINARY_DIR}/package")
target_include_directories(osclab_data PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(osclab_data PRIVATE Eigen3::Eigen ${CMAKE_DL_LIBS} osclab_warnings)

target_include_directories(osclab_model PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/osclab>)
target_link_libraries(osclab_model
    PUBLIC Eigen3::Eigen ${Simbody_LIBRARIES} osclab_data
    PRIVATE yaml-cpp urdfdom::urdfdom_model osclab_io osclab_warnings)


# osclab_trajectory: orientation representations, E and E⁺, splines. Pure Eigen, no Simbody.
add_library(osclab_trajectory
    trajectory/CubicSpline.cpp
    trajectory/Orientation.cpp
    trajectory/PoseInput.cpp
)
target_include_directories(osclab_trajectory PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/osclab>)
target_link_libraries(osclab_trajectory PUBLIC Eigen3::Eigen PRIVATE osclab_warnings)

# osclab_control: the control laws (OperationalLaws is pure) and the lab's controllers.
add_library(osclab_control
    control/Controllers.cpp
    control/ForceStability.cpp
    control/MotionForce.cpp
    control/NullSpace.cpp
    control/TaskHierarchy.cpp
    control/SampledDamping.cpp
    control/OperationalLaws.cpp
    control/UserControllers.cpp
    control/JointLaws.cpp
    control/PoseLaws.cpp
    control/ForceLaws.cpp
)
target_link_libraries(osclab_control PUBLIC osclab_trajectory osclab_model PRIVATE osclab_warnings)

# osclab_simulation: the driver that owns plant, state, integrator and servo.
# osclab_cvode: CVODE behind one shared library that keeps SUNDIALS 6.4 to itself. Debian's
# libSimTKmath exports its own, older copy of SUNDIALS' N_Vector API (N_VNew_Serial, ...); with
# SUNDIALS' shared libraries the dynamic linker binds CVODE's calls to Simbody's copies and CVODE
# receives vectors of the wrong layout. Linking the static archives here with their symbols
# hidden (--exclude-libs) and bound locally (-Bsymbolic) keeps both copies apart.
add_library(osclab_cvode SHARED simulation/CvodeStepper.cpp)
target_include_directories(osclab_cvode PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/osclab>)
target_link_libraries(osclab_cvode
    PUBLIC Eigen3::Eigen ${Simbody_LIBRARIES}
    PRIVATE SUNDIALS::cvode_static SUNDIALS::sunlinsoldense_static SUNDIALS::sunmatrixdense_static
            SUNDIALS::sunnonlinsolfixedpoint_static SUNDIALS::nvecserial_static
            SUNDIALS::generic_static osclab_warnings)
target_link_options(osclab_cvode PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:-Bsymbolic")

add_library(osclab_simulation
    simulation/Simulation.cpp
    simulation/SimbodyStepper.cpp
    simulation/Stepper.cpp
    simulation/Rk4Stepper.cpp
    simulation/Dopri5Stepper.cpp
    simulation/JointAcceleration.cpp
)
target_link_libraries(osclab_simulation PUBLIC osclab_control osclab_model osclab_cvode
    PRIVATE osclab_warnings)

# The version and commit every sidecar records (Version.h), written at every build, changed only
# when they change.
set(OSCLAB_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/Version.cpp)
add_custom_target(osclab_version_file
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
            -DOUT=${OSCLAB_VERSION_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/WriteVersion.cmake
    BYPRODUCTS ${OSCLAB_VERSION_CPP}
    COMMENT "osclab version and commit")

# osclab_session: the typed API (session/Session.h): a session's model, true arm, parameters,
# mode, servo and integrator, its run loop, and the Recorder of gather rows (file or memory).
add_library(osclab_session
    session/Gather.cpp
    session/Recorder.cpp
    session/Session.cpp
    session/SessionGoals.cpp
    session/SessionLog.cpp
    session/SessionForce.cpp
    session/SessionPlant.cpp
    session/SessionRun.cpp
    session/SessionControllers.cpp
    session/SessionPlugins.cpp
    session/ValueRanges.cpp
    ${OSCLAB_VERSION_CPP}
)
add_dependencies(osclab_session osclab_version_file)
target_link_libraries(osclab_session PUBLIC osclab_simulation osclab_io PRIVATE ${CMAKE_DL_LIBS} osclab_warnings)

# osclab_shell: the lab's command shell over a Session, and reruns from the sidecars.
add_library(osclab_shell
    shell/LivePlot.cpp
    shell/Rerun.cpp
    shell/RunScript.cpp
    shell/Shell.cpp
    shell/ShellRecord.cpp
    shell/ShellForce.cpp
    shell/ShellTable.cpp
)
target_link_libraries(osclab_shell PUBLIC osclab_session PRIVATE osclab_warnings)

# osclab_study: the studies (Lab 4 and after; robustness over sweeps) over the shell's scripts and gather files.
add_library(osclab_study
    study/Claims.cpp
    study/Report.cpp
    study/Motion.cpp
    study/ForceReport.cpp
    study/ForceStudy.cpp
    study/Study.cpp
    study/GatherPlots.cpp
    study/Lab4Study.cpp
    study/Lab4Report.cpp
    study/IntegratorStudy.cpp
    study/IntegratorReport.cpp
    study/SingularityStudy.cpp
    study/RedundancyStudy.cpp
    study/RedundancyReport.cpp
    study/RobustnessStudy.cpp
    study/RobustnessReport.cpp
)
target_link_libraries(osclab_study PUBLIC osclab_shell osclab_view osclab_sweep PRIVATE
    osclab_warnings)

# osclab_view: the 3-D views. ArmView is pure (the model's kinematics of a run); ViewerPage
# writes the browser viewer (viewer.js compiled in, three.js from Debian's libjs-three inlined at
# run time); LiveView drives Simbody's Visualizer from the shell.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/view/viewer.js OSCLAB_VIEWER_JS)
configure_file(view/ViewerScript.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/view/ViewerScript.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS view/viewer.js)
add_library(osclab_view
    view/ArmView.cpp
    view/LiveView.cpp
    view/ViewerPage.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/view/ViewerScript.cpp
)
target_link_libraries(osclab_view PUBLIC osclab_shell PRIVATE X11::X11 osclab_warnings)
# Debian's Simbody (built without NDEBUG) spawns simbody-visualizer_d but ships the program as
# simbody-visualizer in its libexec folder: the build links it under the name Simbody asks for,
# in a folder LiveView hands to Simbody's search path (nothing outside the build is touched).
find_program(OSCLAB_SIMBODY_VISUALIZER simbody-visualizer
    PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/simbody/libexec /usr/libexec/simbody
          /usr/lib/simbody/libexec NO_DEFAULT_PATH)
set(OSCLAB_VISUALIZER_LINK_DIR ${PROJECT_BINARY_DIR}/libexec/simbody)
if(OSCLAB_SIMBODY_VISUALIZER)
    file(MAKE_DIRECTORY ${OSCLAB_VISUALIZER_LINK_DIR})
    file(CREATE_LINK ${OSCLAB_SIMBODY_VISUALIZER}
        ${OSCLAB_VISUALIZER_LINK_DIR}/simbody-visualizer_d SYMBOLIC)
else()
    message(STATUS "simbody-visualizer not found: --viz will say so")
endif()
set_source_files_properties(view/LiveView.cpp PROPERTIES
    COMPILE_DEFINITIONS OSCLAB_BUILD_VISUALIZER_DIR="${OSCLAB_VISUALIZER_LINK_DIR}"
    SKIP_PRECOMPILE_HEADERS ON)

# osclab_sweep: parameter sweeps: the spec and its cases (pure), and running them in shards and
# jobs, one row per case, merged into one table.
add_library(osclab_sweep
    sweep/SweepSpec.cpp
    sweep/SweepRun.cpp
    sweep/SweepCases.cpp
)
target_link_libraries(osclab_sweep PUBLIC osclab_shell PRIVATE yaml-cpp muparser::muparser
    osclab_warnings)

# osclab_lab4: the lab as students do it (docs/teaching.md): the starter kit's names (Kit.h,
# installed), `osclab lab4 init`'s kit, and `osclab check lab4`'s items, run in sandboxed children.
add_library(osclab_lab4
    lab4/Check.cpp
    lab4/CheckItems.cpp
    lab4/CheckReport.cpp
    lab4/RemoteKit.cpp
    lab4/Sandbox.cpp
    lab4/StarterKit.cpp
)
target_link_libraries(osclab_lab4 PUBLIC osclab_shell osclab_sweep PRIVATE osclab_warnings)

# Precompiled headers (README, "Build times"): Simbody.h alone takes about 4 s to parse in every
# translation unit that includes it, and most do. One PCH (Simbody, Eigen), made for osclab_model
# and reused by the libraries and programs that include Simbody (gcc takes a PCH only under the
# same command-line macros: hence the per-file definitions above); not for the pure trajectory
# library, the io layer, or the shared CVODE library (other code-generation flags). The tests,
# with macros of their own, make their own.
option(OSCLAB_PCH "Precompile Simbody's and Eigen's headers" ON)
if(OSCLAB_PCH)
    target_precompile_headers(osclab_model PRIVATE
        "${CMAKE_CURRENT_SOURCE_DIR}/model/Simbody.h" <Eigen/Dense>)
endif()
function(osclab_use_pch target)
    if(OSCLAB_PCH)
        target_precompile_headers(${target} REUSE_FROM osclab_model)
    endif()
endfunction()
foreach(t osclab_control osclab_simulation osclab_session osclab_shell osclab_study osclab_view osclab_sweep
        osclab_lab4)
    osclab_use_pch(${t})
endforeach()
