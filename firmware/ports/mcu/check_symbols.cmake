# Fails the build when the image holds anything the freestanding core promises to do without.
execute_process(COMMAND ${NM} -C ${ELF} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on ${ELF}")
endif()
foreach(forbidden malloc free calloc realloc "operator new" "operator delete" __cxa_throw
        __cxa_allocate_exception __gxx_personality_v0 _Unwind_Resume __cxa_begin_catch typeinfo)
  string(FIND "${symbols}" "${forbidden}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "${ELF} links '${forbidden}': firmware/core must not use the heap, exceptions or RTTI")
  endif()
endforeach()
message(STATUS "turntable-fw.elf: no heap, exception or RTTI symbols")
