// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/io/csv.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"

namespace hp::core {

CsvTable CsvTable::parse(std::string_view text, const std::filesystem::path& source)
{
    CsvTable table;
    table.m_source = source;
    auto fail = [&source](std::int64_t line, const std::string& reason) {
        return FileError(str(source.string(), ":", line), reason);
    };
    if (startsWith(text, "\xEF\xBB\xBF"))
        text.remove_prefix(3);

    std::vector<std::vector<std::string>> records;
    std::vector<std::int64_t> lines;
    std::int64_t line = 1;
    std::size_t pos = 0;
    while (pos < text.size()) {
        const std::int64_t recordLine = line;
        std::vector<std::string> fields;
        std::string field;
        bool endOfRecord = false;
        while (!endOfRecord) {
            field.clear();
            if (pos < text.size() && text[pos] == '"') {
                const std::int64_t quoteLine = line;
                ++pos;
                for (;;) {
                    if (pos >= text.size())
                        throw fail(quoteLine, "unterminated quoted field");
                    const char c = text[pos++];
                    if (c == '"') {
                        if (pos < text.size() && text[pos] == '"') {
                            field += '"';
                            ++pos;
                            continue;
                        }
                        break;
                    }
                    if (c == '\n')
                        ++line;
                    field += c;
                }
                if (pos < text.size() && text[pos] != ',' && text[pos] != '\n' &&
                    !(text[pos] == '\r' && pos + 1 < text.size() && text[pos + 1] == '\n'))
                    throw fail(line, "text after a closing quote");
            } else {
                const std::size_t end = text.find_first_of(",\n", pos);
                field.assign(text.substr(pos, end == std::string_view::npos ? end : end - pos));
                pos = end == std::string_view::npos ? text.size() : end;
                if (!field.empty() && field.back() == '\r' &&
                    (pos >= text.size() || text[pos] == '\n'))
                    field.pop_back();
            }
            fields.push_back(field);
            if (pos < text.size() && text[pos] == ',') {
                ++pos;
                continue;
            }
            if (pos < text.size() && text[pos] == '\r')
                ++pos;
            if (pos < text.size() && text[pos] == '\n') {
                ++pos;
                ++line;
            }
            endOfRecord = true;
        }
        if (fields.size() == 1 && fields[0].empty())
            continue; // a blank line
        records.push_back(std::move(fields));
        lines.push_back(recordLine);
    }
    if (records.empty())
        throw FileError(source, "empty CSV file (no header)");
    table.m_header = std::move(records[0]);
    for (std::size_t k = 1; k < records.size(); ++k) {
        if (records[k].size() != table.m_header.size())
            throw fail(lines[k],
                       str("expected ", table.m_header.size(), " fields, got ", records[k].size()));
        table.m_rows.push_back({lines[k], std::move(records[k])});
    }
    return table;
}

CsvTable CsvTable::read(const std::filesystem::path& path, std::uint64_t maxBytes)
{
    return parse(readFile(path, maxBytes), path);
}

std::size_t CsvTable::column(std::string_view name) const
{
    for (std::size_t k = 0; k < m_header.size(); ++k)
        if (m_header[k] == name)
            return k;
    throw FileError(m_source, str("no column '", name, "' (columns: ", join(m_header, ","), ")"));
}

FileError CsvTable::rowError(const CsvRow& row, const std::string& reason) const
{
    return FileError(str(m_source.string(), ":", row.line), reason);
}

std::string csvQuote(std::string_view field)
{
    if (field.find_first_of(",\"\r\n") == std::string_view::npos)
        return std::string(field);
    std::string out = "\"";
    for (const char c : field) {
        if (c == '"')
            out += '"';
        out += c;
    }
    return out + "\"";
}

} // namespace hp::core
