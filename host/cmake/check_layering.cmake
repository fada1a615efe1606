# Run as `cmake -DFOLDER=DIR -DALLOWED="a;b" -DSTAMP=FILE -P check_layering.cmake`: fails naming
# the first source under DIR whose #include "X/..." reaches a folder X that is neither DIR's own
# (a subfolder) nor one of ALLOWED, the folders of the libraries its library links.
cmake_minimum_required(VERSION 3.18)
file(GLOB_RECURSE sources "${FOLDER}/*.cpp" "${FOLDER}/*.hpp")
foreach(source IN LISTS sources)
  file(STRINGS "${source}" includes REGEX "^#include \"[A-Za-z0-9_-]+/")
  foreach(line IN LISTS includes)
    string(REGEX REPLACE "^#include \"([A-Za-z0-9_-]+)/.*" "\\1" dir "${line}")
    if(NOT dir IN_LIST ALLOWED AND NOT IS_DIRECTORY "${FOLDER}/${dir}")
      string(REPLACE ";" ", " allowed_text "${ALLOWED}")
      message(FATAL_ERROR "${source}: includes ${dir}/, below which its library does not link "
                          "(the layering in host/README.md; it may include ${allowed_text})")
    endif()
  endforeach()
endforeach()
file(WRITE "${STAMP}" "")
