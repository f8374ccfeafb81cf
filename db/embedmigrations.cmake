# SPDX-License-Identifier: GPL-3.0-or-later
# Writes migrationlist.cpp: one {version, name, sql} entry per migrations/NNNN_name.sql.
set(body "")
string(REPLACE "|" ";" FILES "${FILES}")
foreach(file IN LISTS FILES)
    get_filename_component(stem ${file} NAME_WE)
    string(REGEX MATCH "^([0-9]+)_(.+)$" matched ${stem})
    if(NOT matched)
        message(FATAL_ERROR "migration file name must be NNNN_name.sql: ${file}")
    endif()
    math(EXPR version "${CMAKE_MATCH_1}")
    file(READ ${file} sql)
    string(APPEND body "    {${version}, \"${CMAKE_MATCH_2}\", R\"hpsql(${sql})hpsql\"},\n")
endforeach()
file(WRITE ${OUT}.tmp "// Generated from db/migrations/*.sql by embedmigrations.cmake.\n"
    "#include \"db/migrations.h\"\n\nnamespace hp::db {\n\n"
    "const std::vector<Migration>& migrations()\n{\n"
    "    static const std::vector<Migration> list = {\n${body}    };\n    return list;\n}\n\n"
    "} // namespace hp::db\n")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
