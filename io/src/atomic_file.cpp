#include "granflow/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "granflow/io/error.hpp"
#include "granflow/io/interrupt.hpp"
#include "granflow/io/output_path.hpp"
#include "granflow/io/stale_temporaries.hpp"

namespace granflow::io {

void write_atomically(const std::string& target, const std::function<void(const std::string&)>& write) {
  check_output_file(target);
  // Through a symbolic link to a regular file: that file is replaced, the link stays.
  const std::string real = resolved_output_path(target);
  remove_stale_temporaries(real);
  const std::string temporary = temporary_path_for(real);
  // Creating the temporary first names the target and the reason if the folder refuses it.
  const int fd = open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw Error(target + ": cannot write (" + std::strerror(errno) + ")");
  close(fd);
  register_temporary(temporary);
  try {
    write(temporary);
  } catch (...) {
    std::remove(temporary.c_str());
    unregister_temporary(temporary);
    throw;
  }
  if (std::rename(temporary.c_str(), real.c_str()) != 0) {
    std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    unregister_temporary(temporary);
    throw Error(target + ": cannot write (" + reason + ")");
  }
  unregister_temporary(temporary);
}

}  // namespace granflow::io
