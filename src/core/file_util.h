// File helpers shared by every module that reads or writes user files.
#pragma once

#include <string>

namespace gesture {

// Reads a whole file; throws Error "io.read" naming the path when it cannot be opened.
std::string ReadFile(const std::string& path);

// Writes via "<path>.tmp-<pid>" then rename(), so a reader never sees a half-written file and a failure leaves
// any previous file intact. Throws Error "io.write" naming the path.
void WriteFileAtomic(const std::string& path, const std::string& contents);

// Temporary path next to `path` for writers that stream (ffmpeg, PNG encoders); commit with CommitTempFile.
std::string TempPathFor(const std::string& path);
void CommitTempFile(const std::string& temp_path, const std::string& final_path);

// 1-based line number of a byte offset in a text (for error messages).
int LineOfOffset(const std::string& text, size_t offset);

}  // namespace gesture
