# ctest: no library source names a command-line flag (issue 17). Libraries name their own fields
# (`AuditOptions::max_failures`, a file's JSON path); cli/field_flags.cpp maps them to flags.
# Input: SOURCE_DIR.
set(offenders "")
foreach(module IN ITEMS geom alloc reliability render python)
  file(GLOB_RECURSE sources "${SOURCE_DIR}/${module}/*.h" "${SOURCE_DIR}/${module}/*.cpp")
  foreach(source IN LISTS sources)
    # A string literal that names a flag: "--x..." or "... --x ..." inside quotes.
    file(STRINGS "${source}" lines REGEX "\"[^\"]*--[a-z]")
    foreach(line IN LISTS lines)
      file(RELATIVE_PATH relative "${SOURCE_DIR}" "${source}")
      string(STRIP "${line}" line)
      string(APPEND offenders "\n  ${relative}: ${line}")
    endforeach()
  endforeach()
endforeach()
if(offenders)
  message(FATAL_ERROR "library sources name command-line flags (name the option's field "
                      "instead, and map it in cli/field_flags.cpp):${offenders}")
endif()
message(STATUS "no library source names a command-line flag")
