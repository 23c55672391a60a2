# Writes OUTPUT, a header defining GLINT_COMMIT: the commit the sources in
# SOURCE_DIR are at ("-modified" when tracked files differ from it), or
# "unknown" outside git. It runs at every build and rewrites the header only
# when the text changes, so that nothing is rebuilt otherwise.
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
                OUTPUT_VARIABLE commit RESULT_VARIABLE failed OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(failed OR commit STREQUAL "")
  set(commit "unknown")
else()
  execute_process(COMMAND git -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
                  OUTPUT_VARIABLE changes RESULT_VARIABLE failed ERROR_QUIET)
  if(NOT failed AND NOT changes STREQUAL "")
    set(commit "${commit}-modified")
  endif()
endif()
set(text "// Written by cli/glint_commit.cmake at build time.\n#define GLINT_COMMIT \"${commit}\"\n")
set(old "")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()
