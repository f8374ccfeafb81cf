// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer harness: the CSV reader must refuse or accept any bytes cleanly, and a table it
// accepts, written back with csvQuote, must parse to the same fields.
#include "core/base/error.h"
#include "core/io/csv.h"

#include <cstdlib>

namespace {

std::string writeRow(const std::vector<std::string>& fields)
{
    std::string line;
    for (std::size_t i = 0; i < fields.size(); ++i) {
        if (i)
            line += ',';
        line += hp::core::csvQuote(fields[i]);
    }
    return line + '\n';
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace hp::core;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    CsvTable table;
    try {
        table = CsvTable::parse(text, "fuzz.csv");
    } catch (const Error&) {
        return 0;
    }
    // Blank records are skipped by the reader, so a single empty field cannot round-trip.
    const auto blank = [](const std::vector<std::string>& f) {
        return f.size() == 1 && f[0].empty();
    };
    if (blank(table.header()))
        return 0;
    std::string again = writeRow(table.header());
    for (const CsvRow& row : table.rows())
        if (!blank(row.fields))
            again += writeRow(row.fields);
    const CsvTable reread = CsvTable::parse(again, "fuzz-again.csv");
    if (reread.header() != table.header())
        std::abort();
    std::size_t k = 0;
    for (const CsvRow& row : table.rows()) {
        if (blank(row.fields))
            continue;
        if (k >= reread.rows().size() || reread.rows()[k].fields != row.fields)
            std::abort(); // writer and reader disagree
        ++k;
    }
    return 0;
}
