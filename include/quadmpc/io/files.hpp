#pragma once
// Output files: written atomically (temporary file in the same folder, flushed, then renamed),
// so an interrupted run never leaves a half-written file under a final name.
#include <filesystem>
#include <string>
#include <string_view>

namespace quadmpc::io {

/// Whether write_file_atomic flushes the file to the disk (fsync) before the rename. Without,
/// a killed process still never leaves a half-written file (the rename is atomic), but a power
/// loss can leave an empty one under the final name.
enum class Flush { kFsync, kNone };

/// Writes content to path atomically. Throws std::runtime_error on an I/O failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content,
                       Flush flush = Flush::kFsync);

/// Flushes every file written so far on the filesystem that holds path (syncfs); false if it
/// could not.
bool flush_filesystem(const std::filesystem::path& path);

/// Reads a whole file. Throws std::runtime_error if it cannot be read.
std::string read_file(const std::filesystem::path& path);

/// Shortest decimal text that reads back to the same double ("nan", "inf", "-inf" otherwise);
/// locale-independent, so logs are byte-identical across machines.
std::string format_double(double value);
void append_double(std::string& out, double value);

}  // namespace quadmpc::io
