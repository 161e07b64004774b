# Included by EmbedKernels.cmake and EmbedText.cmake (both run with cmake -P): turns a file's text
# into a C++ expression of type std::string built from raw string literals, so the text needs no
# escaping. Compilers cap the length of one literal (MSVC at 16 KiB), hence chunks of 8000 bytes.
function(semshade_raw_string_literal text delimiter out_var)
  string(LENGTH "${text}" len)
  set(pieces "")
  set(pos 0)
  while(pos LESS len)
    string(SUBSTRING "${text}" ${pos} 8000 chunk)
    string(APPEND pieces "R\"${delimiter}(${chunk})${delimiter}\"\n")
    math(EXPR pos "${pos} + 8000")
  endwhile()
  if(pieces STREQUAL "")
    set(pieces "\"\"")
  endif()
  set(${out_var} "std::string(${pieces})" PARENT_SCOPE)
endfunction()
