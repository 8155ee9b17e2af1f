# Writes OUT (a C++ file) with osclab's version and the source tree's commit, at build time, and
# only when they changed (configure_file leaves an unchanged file alone): the sidecar of every
# gather file records what produced it. Run by the osclab_version target (src/CMakeLists.txt):
#   cmake -DSOURCE_DIR=... -DVERSION=... -DOUT=... -P WriteVersion.cmake
set(OSCLAB_COMMIT "unknown")
find_program(GIT git)
if(GIT AND EXISTS "${SOURCE_DIR}/.git")
    execute_process(COMMAND ${GIT} -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
        OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
    if(rc EQUAL 0 AND commit)
        set(OSCLAB_COMMIT "${commit}")
        execute_process(COMMAND ${GIT} -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
            OUTPUT_VARIABLE dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
        if(dirty)
            set(OSCLAB_COMMIT "${OSCLAB_COMMIT}+changes")
        endif()
    endif()
endif()
set(OSCLAB_VERSION "${VERSION}")
configure_file("${SOURCE_DIR}/src/Version.cpp.in" "${OUT}" @ONLY)
