// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/files.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <random>
#include <unistd.h>

namespace fs = std::filesystem;

namespace hp::core {
namespace {

std::string errnoText()
{
    return std::strerror(errno);
}

void fsyncFolder(const fs::path& folder)
{
    const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        ::fsync(fd);
        ::close(fd);
    }
}

} // namespace

std::string readFile(const fs::path& path, std::uint64_t maxBytes)
{
    std::error_code ec;
    const auto status = fs::status(path, ec);
    if (ec || !fs::exists(status))
        throw FileError(path, "no such file");
    if (fs::is_directory(status))
        throw FileError(path, "is a folder, expected a file");
    const std::uint64_t size = fs::file_size(path, ec);
    if (ec)
        throw FileError(path, "cannot read size: " + ec.message());
    if (size > maxBytes)
        throw FileError(path, str("file is ", formatBytes(double(size)), ", over the limit of ",
                                  formatBytes(double(maxBytes))));
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw FileError(path, "cannot open: " + errnoText());
    std::string data(size, '\0');
    in.read(data.data(), std::streamsize(size));
    if (std::uint64_t(in.gcount()) != size)
        throw FileError(path, "read failed");
    return data;
}

void writeFileAtomic(const fs::path& path, std::string_view data)
{
    AtomicFileWriter writer(path);
    writer.write(data);
    writer.commit();
}

AtomicFileWriter::AtomicFileWriter(fs::path target)
    : m_target(std::move(target))
{
    std::random_device rd;
    m_temp = m_target;
    m_temp += str(".tmp-", ::getpid(), "-", rd() % 1000000);
    m_fd = ::open(m_temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (m_fd < 0)
        throw FileError(m_target, "cannot create: " + errnoText());
}

AtomicFileWriter::~AtomicFileWriter()
{
    if (m_fd >= 0) {
        ::close(m_fd);
        ::unlink(m_temp.c_str());
    }
}

void AtomicFileWriter::write(std::string_view data)
{
    if (m_fd < 0)
        throw FileError(m_target, "write after commit");
    while (!data.empty()) {
        const ssize_t n = ::write(m_fd, data.data(), data.size());
        if (n < 0) {
            if (errno == EINTR)
                continue;
            throw FileError(m_target, "write failed: " + errnoText());
        }
        data.remove_prefix(std::size_t(n));
    }
}

void AtomicFileWriter::commit()
{
    if (m_fd < 0)
        throw FileError(m_target, "commit twice");
    if (::fsync(m_fd) != 0)
        throw FileError(m_target, "fsync failed: " + errnoText());
    const int fd = m_fd;
    m_fd = -1;
    if (::close(fd) != 0) {
        ::unlink(m_temp.c_str());
        throw FileError(m_target, "close failed: " + errnoText());
    }
    if (::rename(m_temp.c_str(), m_target.c_str()) != 0) {
        const std::string why = errnoText();
        ::unlink(m_temp.c_str());
        throw FileError(m_target, "rename failed: " + why);
    }
    fsyncFolder(m_target.parent_path());
}

fs::path resolveInside(const fs::path& root, const fs::path& relative)
{
    if (relative.empty())
        throw InvalidArgument(relative.string(), "empty path");
    if (relative.is_absolute() || relative.has_root_name() || relative.has_root_directory())
        throw InvalidArgument(relative.string(), "absolute path where a relative one is required");
    for (const auto& part : relative) {
        if (part == "..")
            throw InvalidArgument(relative.string(), "path leaves its output folder ('..')");
    }
    return root / relative;
}

fs::path relativeIfInside(const fs::path& path, const fs::path& base)
{
    std::error_code ec;
    const fs::path absPath = fs::weakly_canonical(fs::absolute(path), ec);
    const fs::path absBase = fs::weakly_canonical(fs::absolute(base), ec);
    const fs::path rel = absPath.lexically_relative(absBase);
    if (rel.empty() || *rel.begin() == "..")
        return absPath;
    return rel;
}

} // namespace hp::core
