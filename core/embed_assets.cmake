# Writes a C++ file defining `const std::vector<EmbeddedAsset>& NAMESPACE::FUNCTION()` that
# holds each file of FILES ('|'-separated, path relative to ROOT) as a string. INCLUDE is
# the header declaring FUNCTION.
set(content "#include \"${INCLUDE}\"\nnamespace ${NAMESPACE} {\nconst std::vector<EmbeddedAsset>& ${FUNCTION}() {\n  static const std::vector<EmbeddedAsset> assets = {\n")
string(REPLACE "|" ";" FILE_LIST "${FILES}")
foreach(f ${FILE_LIST})
  file(RELATIVE_PATH rel ${ROOT} ${f})
  file(READ ${f} hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${hex}")
  string(APPEND content "    {\"${rel}\", std::string({${bytes}})},\n")
endforeach()
string(APPEND content "  };\n  return assets;\n}\n}  // namespace ${NAMESPACE}\n")
file(WRITE ${OUT} "${content}")
