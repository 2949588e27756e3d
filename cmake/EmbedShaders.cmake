# Embeds every GLSL file of shaders/ into a generated C++ source so the binary runs from any
# directory. atelier_embed_shaders(<out.cpp> <files...>) defines
# atelier::shaders::find(name) -> std::string_view (see renderer/src/shader_sources.hpp).
function(atelier_embed_shaders out)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} "-DFILES=${ARGN}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShadersScript.cmake
    DEPENDS ${ARGN} ${PROJECT_SOURCE_DIR}/cmake/EmbedShadersScript.cmake
    COMMENT "Embedding shaders"
    VERBATIM)
endfunction()
