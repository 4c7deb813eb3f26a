add_library(ptet_common STATIC
  atomic_file.cpp
  error.cpp
  json_text.cpp
  reused_thread.cpp
  text_scanner.cpp
)
target_link_libraries(ptet_common PUBLIC ptet_build_flags)
