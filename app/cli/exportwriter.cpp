// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/exportwriter.h"

#include "app/cli/command.h"
#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ostream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace hp::app {
namespace {

constexpr const char* kJournalName = ".handprobe-export";
constexpr std::uint64_t kMaxJournalBytes = std::uint64_t(1) << 30;
constexpr std::size_t kStreamBufferBytes = std::size_t(1) << 20;

} // namespace

Fingerprint& Fingerprint::add(std::string_view text)
{
    // Length first, so ("ab", "c") and ("a", "bc") differ.
    return add(std::int64_t(text.size())).addBytes(text);
}

Fingerprint& Fingerprint::add(std::int64_t value)
{
    char bytes[8];
    for (int k = 0; k < 8; ++k)
        bytes[k] = char(std::uint64_t(value) >> (8 * k));
    return addBytes({bytes, 8});
}

Fingerprint& Fingerprint::addFile(const fs::path& file)
{
    add(file.string());
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(file, ec);
    if (ec)
        return *this;
    const auto time = fs::last_write_time(file, ec);
    return add(std::int64_t(size)).add(ec ? 0 : std::int64_t(time.time_since_epoch().count()));
}

Fingerprint& Fingerprint::addBytes(std::string_view bytes)
{
    m_hash = core::fnv1a(bytes, m_hash);
    return *this;
}

std::string Fingerprint::hex() const
{
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(m_hash));
    return text;
}

const std::string& safeComponent(const std::string& id, std::string_view what)
{
    const auto refuse = [&](std::string_view reason) {
        throw core::InvalidArgument(core::str(what, " '", core::printable(id), "'"),
                                    std::string(reason));
    };
    if (id.empty() || id == "." || id == "..")
        refuse("is not usable as a file name");
    for (const char c : id) {
        if (c == '/' || c == '\\')
            refuse("holds a path separator; refusing to write outside the output folder");
        if (std::uint8_t(c) < 0x20 || c == 0x7f)
            refuse("holds a control character");
    }
    return id;
}

ExportStream::ExportStream(ExportWriter& writer, std::string relative, const Fingerprint& seed)
    : m_writer(&writer)
    , m_relative(std::move(relative))
    , m_fingerprint(seed)
{
    const fs::path target = writer.resolve(m_relative);
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    m_file = std::make_unique<core::AtomicFileWriter>(target);
    m_buffer.reserve(kStreamBufferBytes);
}

ExportStream::ExportStream(ExportStream&&) noexcept = default;
ExportStream::~ExportStream() = default;

void ExportStream::write(std::string_view bytes)
{
    if (!m_file)
        throw core::FileError(m_writer->resolve(m_relative), "write after commit");
    m_fingerprint.addBytes(bytes);
    if (m_buffer.size() + bytes.size() > kStreamBufferBytes)
        flush();
    if (bytes.size() >= kStreamBufferBytes)
        m_file->write(bytes);
    else
        m_buffer += bytes;
}

void ExportStream::flush()
{
    m_file->write(m_buffer);
    m_buffer.clear();
}

bool ExportStream::commit()
{
    if (!m_file)
        throw core::FileError(m_writer->resolve(m_relative), "commit twice");
    const std::string fingerprint = m_fingerprint.hex();
    if (m_writer->complete(m_relative, fingerprint)) {
        m_file.reset(); // removes the temp file
        m_writer->skip();
        return false;
    }
    flush();
    m_file->commit();
    m_file.reset();
    m_writer->recordWritten(m_relative, fingerprint);
    return true;
}

ExportWriter::ExportWriter(fs::path root)
    : m_root(std::move(root))
    , m_start(std::chrono::steady_clock::now())
{
    std::error_code ec;
    fs::create_directories(m_root, ec);
    if (ec || !fs::is_directory(m_root))
        throw core::FileError(m_root, "cannot create the output folder: " + ec.message());
    const fs::path journal = m_root / kJournalName;
    bool cutLine = false;
    if (fs::exists(journal)) {
        const std::string text = core::readFile(journal, kMaxJournalBytes);
        cutLine = !text.empty() && text.back() != '\n';
        std::size_t begin = 0;
        while (begin < text.size()) {
            const std::size_t end = text.find('\n', begin);
            if (end == std::string::npos)
                break; // the last line was cut by a kill: that output is not complete
            const std::string_view line(text.data() + begin, end - begin);
            begin = end + 1;
            const std::size_t a = line.find('\t');
            const std::size_t b = a == std::string_view::npos ? a : line.find('\t', a + 1);
            if (b == std::string_view::npos)
                continue;
            try {
                const std::int64_t size = core::parseInt(line.substr(a + 1, b - a - 1), "size");
                if (size >= 0)
                    m_done[std::string(line.substr(b + 1))] = {std::string(line.substr(0, a)),
                                                               std::uintmax_t(size)};
            } catch (const core::InvalidArgument&) {
                // A damaged line only costs a rewrite of its file.
            }
        }
    }
    m_journal = ::open(journal.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (m_journal < 0)
        throw core::FileError(journal, std::string("cannot open: ") + std::strerror(errno));
    // End a line cut by a kill, so the next record starts on a line of its own.
    if (cutLine && ::write(m_journal, "\n", 1) != 1)
        throw core::FileError(journal, std::string("cannot append: ") + std::strerror(errno));
}

ExportWriter::~ExportWriter()
{
    if (m_journal >= 0)
        ::close(m_journal);
}

fs::path ExportWriter::resolve(const std::string& relative) const
{
    return core::resolveInside(m_root, relative);
}

bool ExportWriter::complete(const std::string& relative, const std::string& fingerprint) const
{
    const auto it = m_done.find(relative);
    if (it == m_done.end() || it->second.fingerprint != fingerprint)
        return false;
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(resolve(relative), ec);
    return !ec && size == it->second.size;
}

void ExportWriter::write(const std::string& relative, std::string_view bytes,
                         const std::string& fingerprint)
{
    const fs::path target = resolve(relative);
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    core::writeFileAtomic(target, bytes);
    record(relative, fingerprint);
}

bool ExportWriter::update(const std::string& relative, std::string_view bytes,
                          const std::string& fingerprint)
{
    if (complete(relative, fingerprint)) {
        skip();
        return false;
    }
    write(relative, bytes, fingerprint);
    return true;
}

ExportStream ExportWriter::stream(const std::string& relative, const Fingerprint& seed)
{
    return ExportStream(*this, relative, seed);
}

void ExportWriter::recordWritten(const std::string& relative, const std::string& fingerprint)
{
    record(relative, fingerprint);
}

void ExportWriter::record(const std::string& relative, const std::string& fingerprint)
{
    const fs::path target = resolve(relative);
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(target, ec);
    if (ec)
        throw core::FileError(target, "was not written: " + ec.message());
    const std::string line = core::str(fingerprint, "\t", size, "\t", relative, "\n");
    if (::write(m_journal, line.data(), line.size()) != ssize_t(line.size()))
        throw core::FileError(m_root / kJournalName,
                              std::string("cannot append: ") + std::strerror(errno));
    m_done[relative] = {fingerprint, size};
    ++m_exported;
}

void ExportWriter::fail(std::string item, std::string error)
{
    m_failures.push_back({std::move(item), std::move(error)});
}

std::string ExportWriter::summaryLine() const
{
    return core::str("exported ", m_exported, ", skipped ", m_skipped, " already complete, ",
                     m_failures.size(), " failed -> ", m_root.string());
}

json ExportWriter::summaryJson() const
{
    json failures = json::array();
    for (const Failure& f : m_failures)
        failures.push_back({{"item", f.item}, {"error", f.error}});
    return {{"out", m_root.string()},
            {"exported", m_exported},
            {"skipped", m_skipped},
            {"failed", failures},
            {"seconds",
             std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count()}};
}

int ExportWriter::finish(CommandContext& ctx, const json& extra) const
{
    if (ctx.json) {
        json j = summaryJson();
        j.update(extra);
        ctx.printJson(j);
    } else {
        ctx.out << summaryLine() << "\n";
        for (const Failure& f : m_failures)
            ctx.err << "failed " << f.item << ": " << f.error << "\n";
    }
    return m_failures.empty() ? 0 : 1;
}

} // namespace hp::app
