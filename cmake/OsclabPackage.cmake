# The installed package: `find_package(osclab)` and `target_link_libraries(app osclab::osclab)`.
#
#   include/osclab/osclab.h and the public headers under include/osclab/ (included as
#     <osclab/session/Session.h> or through the umbrella; none includes Simbody),
#   lib/: the libraries (static, with libosclab_data.so and libosclab_cvode.so shared),
#   lib/cmake/osclab/: osclabConfig.cmake, its version file and the exported targets,
#   share/osclab/: the models and the experiment scripts (found relative to libosclab_data.so;
#     $OSCLAB_DATA overrides), and bin/: the programs.
include(CMakePackageConfigHelpers)

# Finer targets under osclab:: (model, session, ...) and osclab::osclab, everything the API needs.
add_library(osclab_api INTERFACE)
target_link_libraries(osclab_api INTERFACE osclab_session)
target_include_directories(osclab_api INTERFACE
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(osclab_api PROPERTIES EXPORT_NAME osclab)
add_library(osclab::osclab ALIAS osclab_api)
set(OSCLAB_EXPORTED osclab_io osclab_data osclab_model osclab_trajectory osclab_control
    osclab_cvode osclab_simulation osclab_session)
foreach(t ${OSCLAB_EXPORTED})
    string(REPLACE "osclab_" "" short ${t})
    set_target_properties(${t} PROPERTIES EXPORT_NAME ${short})
    add_library(osclab::${short} ALIAS ${t})
endforeach()

# The public headers: the API's, and the pure headers they include.
set(OSCLAB_PUBLIC_HEADERS
    Version.h io/Files.h control/ForceTask.h control/OperationalLaws.h control/TaskSpace.h
    control/UserController.h control/ControllerPlugin.h control/JointLaws.h control/PoseLaws.h control/ForceLaws.h
    contact/ContactReading.h contact/ForceSensor.h contact/Scene.h
    model/ModelDigest.h model/ModelFile.h model/ModelPerturbation.h model/RobotModel.h
    model/OpSpaceData.h model/ChainStructure.h model/Kinematics.h model/SerialChainDynamics.h
    model/UrdfModel.h
    session/Gather.h session/Pose.h session/Recorder.h session/Session.h
    simulation/SimulationErrors.h
    trajectory/CubicSpline.h trajectory/Orientation.h trajectory/PoseInput.h
    lab4/Kit.h)
foreach(h ${OSCLAB_PUBLIC_HEADERS})
    get_filename_component(dir ${h} DIRECTORY)
    install(FILES ${PROJECT_SOURCE_DIR}/src/${h}
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/osclab/${dir} COMPONENT dev)
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/include/osclab/osclab.h
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/osclab COMPONENT dev)

# osclab_build and osclab_warnings are link-only (their flags stay with osclab's own targets).
install(TARGETS ${OSCLAB_EXPORTED} osclab_api osclab_build osclab_warnings
    EXPORT osclabTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT osclabTargets NAMESPACE osclab::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/osclab)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/osclabConfig.cmake.in
    ${PROJECT_BINARY_DIR}/osclabConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/osclab)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/osclabConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/osclabConfig.cmake ${PROJECT_BINARY_DIR}/osclabConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/osclab)

# The same package in the build tree (build/package, packageDirectory()): a student's kit builds
# against a build of osclab with -Dosclab_DIR=build/package (osclab check lab4 does). Its
# <osclab/...> headers are the sources' (a link include/osclab -> src).
export(EXPORT osclabTargets NAMESPACE osclab:: FILE ${PROJECT_BINARY_DIR}/package/osclabTargets.cmake)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/osclabConfig.cmake.in
    ${PROJECT_BINARY_DIR}/package/osclabConfig.cmake
    INSTALL_DESTINATION ${PROJECT_BINARY_DIR}/package)
file(COPY ${PROJECT_BINARY_DIR}/osclabConfigVersion.cmake DESTINATION ${PROJECT_BINARY_DIR}/package)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/package/include)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/package/include/osclab SYMBOLIC)
target_include_directories(osclab_control PUBLIC
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/package/include>)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/models ${PROJECT_SOURCE_DIR}/data/experiments
    ${PROJECT_SOURCE_DIR}/data/scenes ${PROJECT_SOURCE_DIR}/data/lab4
    DESTINATION ${CMAKE_INSTALL_DATADIR}/osclab)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/NOTICE
    DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/osclab)
# The installed programs find libosclab_data.so and libosclab_cvode.so beside them, wherever the
# tree is moved.
file(RELATIVE_PATH bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(osclab study_lab4 study_integrators study_singularity study_redundancy
    study_robustness study_force PROPERTIES INSTALL_RPATH "$ORIGIN/${bin_to_lib}")
install(TARGETS osclab study_lab4 study_integrators study_singularity study_redundancy
    study_robustness study_force RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
