// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace hp::core {

/// Reads a whole file. Throws FileError when it is missing, unreadable or larger than
/// `maxBytes` (a guard against hostile or mistaken inputs).
std::string readFile(const std::filesystem::path& path, std::uint64_t maxBytes = std::uint64_t(4)
                                                                                 << 30);

/// Writes `data` to `path` so that readers see either the old file or the complete new one:
/// temp file in the same folder, fsync, rename, fsync of the folder. Throws FileError.
void writeFileAtomic(const std::filesystem::path& path, std::string_view data);

/// Streaming form of writeFileAtomic: write() any number of times, then commit(). Without
/// commit() the destructor removes the temp file and the target is untouched.
class AtomicFileWriter {
public:
    explicit AtomicFileWriter(std::filesystem::path target);
    AtomicFileWriter(const AtomicFileWriter&) = delete;
    AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
    ~AtomicFileWriter();

    void write(std::string_view data);
    void commit();
    const std::filesystem::path& target() const noexcept { return m_target; }

private:
    std::filesystem::path m_target;
    std::filesystem::path m_temp;
    int m_fd = -1;
};

/// Resolves `relative` (a path that came from data: a track name, a file column) inside
/// `root`, refusing absolute paths and any ".." component, so data cannot make us write
/// outside an output folder. Throws InvalidArgument naming the offending path.
std::filesystem::path resolveInside(const std::filesystem::path& root,
                                    const std::filesystem::path& relative);

/// `path` relative to `base` when it lies below it, else the absolute path (used to store
/// media paths relative to the project file so a project folder can move).
std::filesystem::path relativeIfInside(const std::filesystem::path& path,
                                       const std::filesystem::path& base);

} // namespace hp::core
