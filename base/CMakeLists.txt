# base: the error type, fds, mappings, files, text, union-find, hashing, malloc policy, modules,
# medians.
# Depends on nothing of the project and on no third-party library.
shadescan_library(shadescan_base
  HEADERS error.hpp owned_fd.hpp mapped_buffer.hpp files.hpp text.hpp union_find.hpp hash.hpp
          frame_memory.hpp module.hpp order_statistics.hpp
  SOURCES error.cpp owned_fd.cpp files.cpp text.cpp hash.cpp frame_memory.cpp module.cpp
  PRIVATE ${CMAKE_DL_LIBS})
