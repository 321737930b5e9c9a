# Run by the build (tools/CMakeLists.txt): write one document the travlearn
# tool generates from its option tables.
#   cmake -DTL_TOOL=<tool> -DTL_EMULATOR=<a|b|c or empty> -DTL_WHAT=<man|bash>
#         -DTL_OUT=<file> -P gen_doc.cmake
# The emulator (a cross build's qemu-user) travels '|'-separated.
string(REPLACE "|" ";" emulator "${TL_EMULATOR}")
if(TL_WHAT STREQUAL "man")
  set(args help --man)
else()
  set(args help --completion ${TL_WHAT})
endif()
execute_process(COMMAND ${emulator} ${TL_TOOL} ${args}
  OUTPUT_FILE ${TL_OUT}.tmp RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(REMOVE ${TL_OUT}.tmp)
  message(FATAL_ERROR "${TL_TOOL} ${args} failed (${rc})")
endif()
file(RENAME ${TL_OUT}.tmp ${TL_OUT})
