# Embeds the GLSL files of shaders/ into a C++ source: shader_source("name.frag") returns the
# text. Configure-time, with the files as configure dependencies, so an edit re-embeds them.
# embed_shaders(output [NAMESPACE ns] files...): the function is ns::shader_source
# (tonemap::gpu by default; the terrain's shaders/terrain/ are terrain::shader_source).
function(embed_shaders output)
  cmake_parse_arguments(PARSE_ARGV 1 EMBED "" "NAMESPACE" "")
  if(NOT EMBED_NAMESPACE)
    set(EMBED_NAMESPACE tonemap::gpu)
  endif()
  set(entries "")
  foreach(path IN LISTS EMBED_UNPARSED_ARGUMENTS)
    get_filename_component(name "${path}" NAME)
    file(READ "${path}" text)
    string(APPEND entries "    {\"${name}\", R\"glsl(${text})glsl\"},\n")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${path}")
  endforeach()
  file(CONFIGURE OUTPUT "${output}" CONTENT [==[// Generated from shaders/ by cmake/EmbedShaders.cmake: do not edit.
#include <map>
#include <string>
#include <string_view>

namespace @EMBED_NAMESPACE@ {

std::string_view shader_source(std::string_view name) {
  static const std::map<std::string_view, std::string_view> sources = {
@entries@  };
  const auto it = sources.find(name);
  return it == sources.end() ? std::string_view() : it->second;
}

}  // namespace @EMBED_NAMESPACE@
]==] @ONLY)
endfunction()
