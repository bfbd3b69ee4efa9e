# Run after lcm-gen --python (-DDIR=<the --ppath>): lcm-gen 1.3's Python
# initialises a byte array to "" (a str), which its own encode() passes to
# bytearray(): a message whose byte array was never set (frame_t.data of a
# TRANSPORT_SHM frame) raised TypeError in Python 3. The byte arrays start as
# b"" instead (found by ecosystem.python_roundtrip).
file(GLOB modules ${DIR}/stickies/*.py)
foreach(m ${modules})
  file(READ ${m} s)
  string(REGEX MATCHALL "bytearray\\(self\\.[A-Za-z0-9_]+\\[" uses "${s}")
  set(changed FALSE)
  foreach(use ${uses})
    string(REGEX REPLACE "bytearray\\(self\\.([A-Za-z0-9_]+)\\[" "\\1" name "${use}")
    string(REPLACE "self.${name} = \"\"\n" "self.${name} = b\"\"\n" fixed "${s}")
    if(fixed STREQUAL s AND NOT s MATCHES "self\\.${name} = b\"\"\n")
      message(FATAL_ERROR "${m}: no initialisation of the byte array ${name} to fix")
    endif()
    set(s "${fixed}")
    set(changed TRUE)
  endforeach()
  if(changed)
    file(WRITE ${m} "${s}")
  endif()
endforeach()
