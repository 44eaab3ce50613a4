# Writes OUTPUT from INPUT with the project version and the git commit of SOURCE_DIR.
# Runs at every build (cmake -P), and configure_file rewrites OUTPUT only when its text
# changes, so a new commit recompiles one file and relinks the programs, nothing more.
# Usage: cmake -DSOURCE_DIR=... -DINPUT=... -DOUTPUT=... -DKUMITE_VERSION=... -P stamp_version.cmake
set(KUMITE_GIT_COMMIT "")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
  if(rc EQUAL 0 AND commit)
    set(KUMITE_GIT_COMMIT "${commit}")
    execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
                    OUTPUT_VARIABLE changes ERROR_QUIET)
    if(changes)
      string(APPEND KUMITE_GIT_COMMIT "-dirty")
    endif()
  endif()
endif()
configure_file("${INPUT}" "${OUTPUT}" @ONLY)
