#pragma once
// Reading a whole input text file (scene, rheology, CSV): a folder, a missing or unreadable file
// is a granflow::Error naming the path, what it should be, and the reason.
#include <string>

namespace granflow::io {

// what: "scene file", "rheology file", ... for the message.
std::string read_text_file(const std::string& path, const std::string& what);

}  // namespace granflow::io
