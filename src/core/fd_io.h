// Writing a whole buffer to a file descriptor, for the writers that hold one (atomic files, the pipes to and from
// forked processes): write(2) may take part of it, or be interrupted by a signal.
#pragma once

#include <cstddef>

namespace gesture {

// Writes all `size` bytes, retrying after EINTR; returns 0, or the errno of the write that failed (EIO when a
// write took nothing). Async-signal-safe apart from errno: usable in a forked child.
int WriteAllToFd(int fd, const void* data, size_t size);

}  // namespace gesture
