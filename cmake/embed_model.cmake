# lnt_embed_model(TARGET NAME XML): compiles the MJCF file XML into TARGET as
# the string lnt::models::NAME, so the library carries its models with it.
function(lnt_embed_model target name xml)
  file(READ ${xml} content)
  set(out ${CMAKE_BINARY_DIR}/generated/models/${name}.cpp)
  file(CONFIGURE OUTPUT ${out} CONTENT
"// Generated from ${xml}; do not edit.
namespace lnt::models {
extern const char* const ${name};
const char* const ${name} = R\"lnt_mjcf(@content@)lnt_mjcf\";
}  // namespace lnt::models
" @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${xml})
  target_sources(${target} PRIVATE ${out})
endfunction()
