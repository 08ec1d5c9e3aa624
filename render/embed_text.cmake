# Writes OUT: a C++ file defining `const char* const NAME` as the text of INPUT (a raw string).
file(READ "${INPUT}" text)
string(FIND "${text}" ")thrustspace_text\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter")
endif()
file(WRITE "${OUT}.tmp" "// Generated from ${INPUT} by render/embed_text.cmake.\nnamespace ${NAMESPACE} {\nextern const char* const ${NAME};\nconst char* const ${NAME} = R\"thrustspace_text(${text})thrustspace_text\";\n}\n")
execute_process(COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${OUT}.tmp" "${OUT}")
file(REMOVE "${OUT}.tmp")
