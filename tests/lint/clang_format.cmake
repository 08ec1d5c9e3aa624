# ctest: every C++ source follows .clang-format (issue 17; checked with clang-format 14, Debian
# 12's). Inputs: SOURCE_DIR, CLANG_FORMAT.
cmake_policy(SET CMP0007 NEW)
if(NOT CLANG_FORMAT)
  message(FATAL_ERROR "clang-format is not installed (Debian package clang-format, README (b))")
endif()
execute_process(COMMAND "${CLANG_FORMAT}" --version OUTPUT_VARIABLE version)
if(NOT version MATCHES "version 14\\.")
  message(FATAL_ERROR "the format is checked with clang-format 14, found: ${version}")
endif()
execute_process(COMMAND git ls-files "*.cpp" "*.h" WORKING_DIRECTORY "${SOURCE_DIR}"
                OUTPUT_VARIABLE listed RESULT_VARIABLE rc)
if(rc EQUAL 0 AND listed)
  string(REPLACE "\n" ";" sources "${listed}")
else()  # not a git checkout (a tarball): every source under the module folders
  file(GLOB_RECURSE sources RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/*.cpp" "${SOURCE_DIR}/*.h")
  list(FILTER sources EXCLUDE REGEX "^build")
endif()
list(FILTER sources EXCLUDE REGEX "^tests/fuzz/regressions/|^$")
# One clang-format process for every file (one per file took 26 s of the suite): it names each
# file that differs in its "FILE:LINE:COL: error: code should be clang-formatted" lines.
execute_process(COMMAND "${CLANG_FORMAT}" --dry-run -Werror ${sources}
                WORKING_DIRECTORY "${SOURCE_DIR}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
set(unformatted "")
if(NOT rc EQUAL 0)
  string(REGEX MATCHALL "[^\n:]+:[0-9]+:[0-9]+: error: code should be clang-formatted" hits "${err}")
  set(files "")
  foreach(hit IN LISTS hits)
    string(REGEX REPLACE ":[0-9]+:[0-9]+: error:.*" "" file "${hit}")
    list(APPEND files "${file}")
  endforeach()
  list(REMOVE_DUPLICATES files)
  foreach(file IN LISTS files)
    string(APPEND unformatted "\n  ${file}")
  endforeach()
  if(NOT files)  # it failed for another reason (a file it cannot read): say so
    message(FATAL_ERROR "clang-format failed (${rc}):\n${err}")
  endif()
endif()
if(unformatted)
  message(FATAL_ERROR "sources that differ from .clang-format (clang-format -i FILE):${unformatted}")
endif()
list(LENGTH sources count)
message(STATUS "${count} sources follow .clang-format")
