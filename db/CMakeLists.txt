# SPDX-License-Identifier: GPL-3.0-or-later
# handprobe::db: the project store on the SQLite C API. Depends on the core modules whose types
# it stores (not all of core, so the sanitizer build compiles only those); no Qt.

# Migrations are the SQL files in migrations/, numbered NNNN_name.sql; they are compiled in.
file(GLOB hp_migration_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/migrations/*.sql)
list(SORT hp_migration_files)
string(REPLACE ";" "|" hp_migration_files_escaped "${hp_migration_files}")
set(hp_migrations_cpp ${CMAKE_CURRENT_BINARY_DIR}/migrationlist.cpp)
add_custom_command(OUTPUT ${hp_migrations_cpp}
    COMMAND ${CMAKE_COMMAND} -DOUT=${hp_migrations_cpp} "-DFILES=${hp_migration_files_escaped}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embedmigrations.cmake
    DEPENDS ${hp_migration_files} ${CMAKE_CURRENT_SOURCE_DIR}/embedmigrations.cmake
    COMMENT "Embedding project schema migrations"
    VERBATIM)

hp_add_library(hp_db ALIAS db
    SOURCES connection.cpp migrations.cpp project.cpp videorepository.cpp jobrepository.cpp
            detectionrepository.cpp narrationrepository.cpp trackrepository.cpp
            labelrepository.cpp roirepository.cpp evalrunrepository.cpp handmask.cpp
            ${hp_migrations_cpp}
    INCLUDE_DIR ${PROJECT_SOURCE_DIR}
    PUBLIC_LIBS hp_core_base hp_core_geom hp_core_imaging hp_core_io hp_core_labels hp_core_roi
                hp_core_tracks
    PRIVATE_LIBS SQLite::SQLite3 nlohmann_json::nlohmann_json)
