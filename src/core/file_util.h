// File helpers shared by every module that reads or writes user files.
#pragma once

#include <cstdint>
#include <string>

namespace gesture {

// Default limit of ReadFile: far above any document, clip, index or timings file a user writes, low enough that
// a wrong path (a log, a video) is refused before it is held in memory.
inline constexpr std::uint64_t kMaxInputFileBytes = std::uint64_t{256} << 20;
// For the binary data files that are large by nature: word-vector tables, model weights, audio, check scratch.
inline constexpr std::uint64_t kMaxDataFileBytes = std::uint64_t{4} << 30;

// Reads a whole regular file of at most `max_bytes`. Throws Error "io.read" naming the path when the path holds a
// NUL byte (it would name another file), cannot be opened, is not a regular file (a device such as /dev/zero, a
// FIFO or a folder would never end or means a wrong path), is larger than `max_bytes`, or a read fails.
std::string ReadFile(const std::string& path, std::uint64_t max_bytes = kMaxInputFileBytes);

// "1.5 MiB", "256 MiB", "312 bytes": a byte count for messages.
std::string FormatByteSize(std::uint64_t bytes);

// Writes via "<path>.tmp-<pid>" then rename(), so a reader never sees a half-written file and a failure leaves
// any previous file intact. Throws Error "io.write" naming the path.
void WriteFileAtomic(const std::string& path, const std::string& contents);

// Temporary path next to `path` for writers that stream (ffmpeg, PNG encoders); commit with CommitTempFile.
std::string TempPathFor(const std::string& path);
void CommitTempFile(const std::string& temp_path, const std::string& final_path);

// 1-based line number of a byte offset in a text (for error messages).
int LineOfOffset(const std::string& text, size_t offset);

}  // namespace gesture
