// SPDX-License-Identifier: GPL-3.0-or-later
// The rules every batch `handprobe export ...` command shares (issue #11): outputs are written
// atomically (temp file + rename), only inside the --out folder, and a rerun after a kill
// writes only what is missing or out of date; each run ends with one summary line.
#pragma once

#include "core/base/bytes.h"

#include <nlohmann/json_fwd.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace hp::core {
class AtomicFileWriter;
}

namespace hp::app {

struct CommandContext;
class ExportWriter;

/// What an output is made from (the export's options, the source files, ids), hashed to 64
/// bits: equal fingerprints mean the export would write the same file again.
class Fingerprint {
public:
    Fingerprint& add(std::string_view text);
    Fingerprint& add(std::int64_t value);
    /// A source file's path, size and modification time (not its bytes, so large inputs cost
    /// one stat); a missing file adds only its path.
    Fingerprint& addFile(const std::filesystem::path& file);
    /// The bytes of a stream, without a length: any split of the same bytes into calls gives
    /// the same hash (ExportStream hashes what it writes piece by piece).
    Fingerprint& addBytes(std::string_view bytes);
    /// 16 lower-case hex digits.
    std::string hex() const;

private:
    std::uint64_t m_hash = core::kFnv1aOffset;
};

/// `id` (a video id, a segment or frame name read from a project) checked for use as one
/// path component: throws core::InvalidArgument("<what> '<id>'", reason) when it is empty,
/// "." or "..", or holds '/', '\\' or a control character.
const std::string& safeComponent(const std::string& id, std::string_view what);

/// One output of an ExportWriter written piece by piece, so a document of any size costs
/// memory for one piece (and a 1 MiB buffer): the pieces go to a temp file beside the output,
/// and the output's fingerprint is the hash of its bytes. Movable, not copyable; destroying
/// it without commit() removes the temp file and records nothing.
class ExportStream {
public:
    ExportStream(ExportStream&&) noexcept;
    ExportStream& operator=(ExportStream&&) = delete;
    ~ExportStream();

    /// Appends `bytes`. Throws core::FileError (a full disk names the output).
    void write(std::string_view bytes);
    /// Renames the temp file into place and records the output as complete, or, when the
    /// output is already complete with the same bytes, drops the temp file (the old file and
    /// its modification time stay) and counts one skip. Returns whether it wrote.
    bool commit();

private:
    friend class ExportWriter;
    ExportStream(ExportWriter& writer, std::string relative, const Fingerprint& seed);
    void flush();

    ExportWriter* m_writer;
    std::string m_relative;
    Fingerprint m_fingerprint;
    std::unique_ptr<core::AtomicFileWriter> m_file;
    std::string m_buffer;
};

/// One export run into an output folder. Completed outputs are listed in the folder's
/// journal `.handprobe-export` (one appended line per file: fingerprint, size, relative path,
/// each line one write(2) on an O_APPEND descriptor, so shard processes exporting into the
/// same folder do not interleave lines). An output counts as complete when its last journal
/// line has the current fingerprint and the file still has the recorded size; a line cut by
/// a kill is ignored. Not thread-safe: one command's thread uses it.
class ExportWriter {
public:
    /// Creates `root` when missing and reads its journal (at most 1 GiB). Throws
    /// core::FileError when the folder cannot be created or the journal not read.
    explicit ExportWriter(std::filesystem::path root);
    ExportWriter(const ExportWriter&) = delete;
    ExportWriter& operator=(const ExportWriter&) = delete;
    ~ExportWriter();

    const std::filesystem::path& root() const noexcept { return m_root; }

    /// `relative` inside the root; throws core::InvalidArgument for an absolute path or a
    /// ".." component (see core::resolveInside).
    std::filesystem::path resolve(const std::string& relative) const;
    /// Whether `relative` was completed from `fingerprint` and is still intact. Counts nothing.
    bool complete(const std::string& relative, const std::string& fingerprint) const;

    /// Writes `bytes` to `relative` atomically (creating its folders) and records it as
    /// complete; counts one exported file. Throws core::FileError.
    void write(const std::string& relative, std::string_view bytes, const std::string& fingerprint);
    /// write() unless `relative` is complete from `fingerprint`, which then counts one skip.
    /// Returns whether it wrote. Throws core::FileError.
    bool update(const std::string& relative, std::string_view bytes,
                const std::string& fingerprint);
    /// An output written piece by piece (ExportStream), its fingerprint `seed` (the export's
    /// options) followed by its bytes. Creates its folders; throws core::FileError or
    /// core::InvalidArgument as write().
    ExportStream stream(const std::string& relative, const Fingerprint& seed);
    /// Records `relative`, already written atomically by another writer (core::writeNpy,
    /// core::AtomicFileWriter), as complete; counts one exported file.
    void recordWritten(const std::string& relative, const std::string& fingerprint);
    /// Counts `files` outputs left alone because they are complete.
    void skip(long long files = 1) { m_skipped += files; }
    /// Counts a failed item (a hostile id, an unreadable source); the export goes on.
    void fail(std::string item, std::string error);

    long long exported() const noexcept { return m_exported; }
    long long skipped() const noexcept { return m_skipped; }
    std::size_t failed() const noexcept { return m_failures.size(); }

    /// "exported N, skipped M already complete, K failed -> ROOT".
    std::string summaryLine() const;
    /// {"out", "exported", "skipped", "failed": [{"item", "error"}], "seconds"}.
    nlohmann::json summaryJson() const;
    /// The common end of an export command: --json prints summaryJson() merged with `extra`,
    /// else the summary line and one "failed ITEM: ERROR" line per failure on stderr.
    /// Returns the exit code: 1 when an item failed, else 0.
    int finish(CommandContext& ctx, const nlohmann::json& extra) const;

private:
    struct Entry {
        std::string fingerprint;
        std::uintmax_t size = 0;
    };
    void record(const std::string& relative, const std::string& fingerprint);

    std::filesystem::path m_root;
    std::unordered_map<std::string, Entry> m_done;
    int m_journal = -1;
    long long m_exported = 0;
    long long m_skipped = 0;
    struct Failure {
        std::string item;
        std::string error;
    };
    std::vector<Failure> m_failures;
    std::chrono::steady_clock::time_point m_start;
};

} // namespace hp::app
