# Embeds INPUT (a text file) as `const char* NAME` in OUTPUT (a .cpp), so that the program
# carries its templates and needs no files at run time.
file(READ "${INPUT}" content)
set(text "// Generated from ${INPUT} by report/cmake/embed_text.cmake.\nnamespace washboard::report::templates {\nextern const char* const ${NAME};\nconst char* const ${NAME} = R\"WBTEMPLATE(${content})WBTEMPLATE\";\n}\n")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()
