# Run after lcm-gen --cpp (-DDIR=<the --cpp-hpath>): makes the generated
# decoders refuse bad lengths instead of trusting them. lcm-gen 1.4's C++
# decode
#   - of a string: checks only len > bytes left, then assign(p, len - 1):
#     len 0 or negative threw std::length_error out of the LCM handler
#     (the service terminated), INT_MIN read 2 GB past the datagram (SIGSEGV);
#   - of a variable-length array: resize(count) before checking that the
#     elements are there: -1 threw, 2^31-1 floats allocated and zeroed 8 GB.
# Every element takes at least one byte, so a count above the bytes left is
# refused before the resize. Found by tests/fuzz (docs/fuzzing.md).
file(GLOB headers ${DIR}/stickies/*.hpp)
foreach(h ${headers})
  file(READ ${h} s)
  string(REGEX REPLACE "if\\((__[A-Za-z0-9_]+_len__) > maxlen - pos\\) return -1;"
         "if(\\1 < 1 || \\1 > maxlen - pos) return -1;" s "${s}")
  string(REGEX REPLACE "([ ]*)this->([A-Za-z0-9_]+)\\.resize\\(this->([A-Za-z0-9_]+)\\);"
         "\\1if(this->\\3 < 0 || this->\\3 > maxlen - pos) return -1;  // harden_decode.cmake\n\\1this->\\2.resize(this->\\3);"
         s "${s}")
  # Every string length and array count must now be guarded.
  string(REGEX MATCH "if\\(__[A-Za-z0-9_]+_len__ > maxlen" unguarded_string "${s}")
  string(REGEX MATCHALL "\\.resize\\(" resizes "${s}")
  string(REGEX MATCHALL "harden_decode\\.cmake" guards "${s}")
  list(LENGTH resizes n_resizes)
  list(LENGTH guards n_guards)
  if(unguarded_string OR NOT n_resizes EQUAL n_guards)
    message(FATAL_ERROR "harden_decode.cmake: ${h}: a decoder is not guarded (lcm-gen changed its output?)")
  endif()
  file(WRITE ${h} "${s}")
endforeach()
