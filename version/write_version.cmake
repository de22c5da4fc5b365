# Run at every build (cmake -P): writes OUTPUT from version.cpp.in with the project version and
# the source tree's commit. configure_file leaves OUTPUT untouched when nothing changed, so only a
# new commit (or a tree turning dirty) recompiles it.
# In: SOURCE_DIR, TEMPLATE, OUTPUT, CRUSHBAND_VERSION, GIT_EXECUTABLE (may be empty).
set(CRUSHBAND_COMMIT "unknown")
# Only the project's own checkout: a tarball unpacked inside another repository is not that one.
if(GIT_EXECUTABLE AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty
                  WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE described OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE git_failed ERROR_QUIET)
  if(NOT git_failed AND described)
    set(CRUSHBAND_COMMIT "${described}")
  endif()
endif()
configure_file("${TEMPLATE}" "${OUTPUT}" @ONLY)
