#pragma once
// File access for every tool: every failure is an InputError that names the file.

#include <string>

namespace seek {

std::string read_text_file(const std::string& path);
// Writes through a temporary file and a rename, so a reader never sees half a file.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace seek
