add_subdirectory(seekctl)
