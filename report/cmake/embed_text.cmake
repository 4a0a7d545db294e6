# Embeds INPUT (a text file) as `const char* NAME` in OUTPUT (a .cpp), so that the program
# carries its templates and needs no files at run time.
file(READ "${INPUT}" content)
include(${CMAKE_CURRENT_LIST_DIR}/write_if_changed.cmake)
set(text "// Generated from ${INPUT} by report/cmake/embed_text.cmake.\nnamespace washboard::report::templates {\nextern const char* const ${NAME};\nconst char* const ${NAME} = R\"WBTEMPLATE(${content})WBTEMPLATE\";\n}\n")
write_if_changed("${OUTPUT}" "${text}")
