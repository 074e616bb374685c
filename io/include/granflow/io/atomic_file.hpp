#pragma once
// Writes that never leave a partial file under the requested name: write to a temporary in the
// same folder, then rename(2), which is atomic on POSIX file systems. If the writer throws (or
// the process dies), the target is untouched and the temporary is removed (or left with a
// ".tmp." name that no reader asks for).
#include <functional>
#include <string>

namespace granflow::io {

// Checks target (output_path.hpp), removes leftover temporaries of killed earlier writes
// (stale_temporaries.hpp), creates the temporary, calls write(temporary_path), then renames the
// temporary to target (through a symbolic link to a regular file: to that file). Throws
// granflow::Error naming the target and the reason if the check, the creation or the rename
// fails. While write runs, SIGINT or SIGTERM removes the temporary (interrupt.hpp).
void write_atomically(const std::string& target, const std::function<void(const std::string&)>& write);

}  // namespace granflow::io
