// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/base/error.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

/// One record of a CSV file and the line it starts on (1-based; the header is line 1).
struct CsvRow {
    std::int64_t line = 0;
    std::vector<std::string> fields;
};

/// A CSV file read whole: the header row and the records (RFC 4180: comma separated, fields
/// optionally in double quotes with "" for a quote, quoted fields may hold commas and line
/// breaks; CRLF or LF line ends; a UTF-8 byte-order mark is skipped; blank lines are skipped).
/// Every record must have as many fields as the header.
class CsvTable {
public:
    /// Parses `text`; errors are core::FileError "<source>:<line>: reason" (unterminated
    /// quote, text after a closing quote, wrong field count).
    static CsvTable parse(std::string_view text, const std::filesystem::path& source);
    /// Reads and parses a file of at most `maxBytes`.
    static CsvTable read(const std::filesystem::path& path,
                         std::uint64_t maxBytes = std::uint64_t(1) << 30);

    const std::vector<std::string>& header() const noexcept { return m_header; }
    const std::vector<CsvRow>& rows() const noexcept { return m_rows; }
    const std::filesystem::path& source() const noexcept { return m_source; }
    /// Index of column `name`; throws core::FileError "<source>: no column 'name'".
    std::size_t column(std::string_view name) const;
    /// A FileError "<source>:<line>: <reason>" for reporting a bad value in `row`.
    FileError rowError(const CsvRow& row, const std::string& reason) const;

private:
    std::filesystem::path m_source;
    std::vector<std::string> m_header;
    std::vector<CsvRow> m_rows;
};

/// Quotes `field` for CSV output when it contains a comma, quote or line break (as Python's
/// csv module and pandas do with QUOTE_MINIMAL).
std::string csvQuote(std::string_view field);

} // namespace hp::core
