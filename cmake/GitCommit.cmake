# Writes OUTPUT, a header defining BAGFLOW_GIT_COMMIT: `git rev-parse HEAD` of SOURCE_DIR, with "-dirty" when
# tracked files have changes, or "unknown" outside a git checkout. Run at every build (core/CMakeLists.txt);
# the header is rewritten only when the commit changes, so nothing recompiles otherwise.
set(commit "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" rev-parse HEAD
                  RESULT_VARIABLE rev_result OUTPUT_VARIABLE rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(rev_result EQUAL 0 AND rev)
    set(commit "${rev}")
    execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
                    RESULT_VARIABLE status_result OUTPUT_VARIABLE changes ERROR_QUIET)
    if(status_result EQUAL 0 AND NOT changes STREQUAL "")
      string(APPEND commit "-dirty")
    endif()
  endif()
endif()
file(WRITE "${OUTPUT}.tmp" "#pragma once\n#define BAGFLOW_GIT_COMMIT \"${commit}\"\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
