# Writes OUT: the studio page (HTML, JS) as C++ raw string literals, so the binary serves it without any file.
file(READ "${HTML}" html)
file(READ "${JS}" js)
foreach(text IN ITEMS "${html}" "${js}")
  string(FIND "${text}" ")studio_asset" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "a studio web file contains the raw-string delimiter ')studio_asset'")
  endif()
endforeach()
file(WRITE "${OUT}.tmp"
  "// Generated from src/studio/web by src/studio/embed_web_assets.cmake.\n#pragma once\n#include <string_view>\n"
  "namespace gesture::studio {\n"
  "inline constexpr std::string_view kStudioHtml = R\"studio_asset(${html})studio_asset\";\n"
  "inline constexpr std::string_view kStudioJs = R\"studio_asset(${js})studio_asset\";\n"
  "}  // namespace gesture::studio\n")
file(RENAME "${OUT}.tmp" "${OUT}")
