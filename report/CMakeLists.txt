file(GLOB report_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/detail/*.cpp)

# The git commit and dirty flag, refreshed at every build (provenance in the report).
set(git_header ${CMAKE_CURRENT_BINARY_DIR}/generated/report/git_version.h)
add_custom_target(washboard_git_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${WASHBOARD_SOURCE_DIR} -DOUTPUT=${git_header}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_version.cmake
  BYPRODUCTS ${git_header}
  COMMENT "" VERBATIM)

# HTML templates compiled in.
set(template_sources)
foreach(name index_html compare_html)
  set(input ${CMAKE_CURRENT_SOURCE_DIR}/templates/${name}.mustache)
  set(output ${CMAKE_CURRENT_BINARY_DIR}/generated/template_${name}.cpp)
  add_custom_command(OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${output} -DNAME=${name}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
    DEPENDS ${input} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
            ${CMAKE_CURRENT_SOURCE_DIR}/cmake/write_if_changed.cmake VERBATIM)
  list(APPEND template_sources ${output})
endforeach()

add_library(washboard_report STATIC ${report_sources} ${template_sources})
add_dependencies(washboard_report washboard_git_version)
target_include_directories(washboard_report PUBLIC ${WASHBOARD_INCLUDE_ROOT}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(washboard_report PUBLIC washboard_fit washboard_sim washboard_render
  washboard_core nlohmann_json::nlohmann_json)
