#pragma once
// Writes that never leave a partial file under the requested name: write to a temporary in the
// same folder, then rename(2), which is atomic on POSIX file systems. If the writer throws (or
// the process dies), the target is untouched and the temporary is removed (or left with a
// ".tmp." name that no reader asks for).
#include <functional>
#include <string>

namespace granflow::io {

// Calls write(temporary_path), then renames the temporary to target. Throws granflow::Error
// naming the target if the folder is missing or the rename fails.
void write_atomically(const std::string& target, const std::function<void(const std::string&)>& write);

}  // namespace granflow::io
