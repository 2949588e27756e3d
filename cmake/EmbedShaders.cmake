# Embeds files into a generated C++ source so the binary runs from any directory.
# atelier_embed_files(<out.cpp> <namespace> <files...>) defines, in that namespace,
#   std::string_view find(std::string_view name)      // text of the file with that name, or {}
#   std::vector<std::string_view> names()              // every embedded file name, sorted
function(atelier_embed_files out ns)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DNS=${ns} "-DFILES=${ARGN}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShadersScript.cmake
    DEPENDS ${ARGN} ${PROJECT_SOURCE_DIR}/cmake/EmbedShadersScript.cmake
    COMMENT "Embedding ${ns} files"
    VERBATIM)
endfunction()
