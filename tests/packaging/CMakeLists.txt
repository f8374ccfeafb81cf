# SPDX-License-Identifier: GPL-3.0-or-later
# Desktop metadata validation and the Debian package, installed into a scratch root.
find_program(HP_DESKTOP_FILE_VALIDATE desktop-file-validate)
if(HP_DESKTOP_FILE_VALIDATE)
    add_test(NAME desktop_file_validate COMMAND ${HP_DESKTOP_FILE_VALIDATE} ${HP_DESKTOP_FILE})
endif()
find_program(HP_APPSTREAMCLI appstreamcli)
if(HP_APPSTREAMCLI)
    add_test(NAME appstream_validate
             COMMAND ${HP_APPSTREAMCLI} validate --no-net --explain ${HP_METAINFO_FILE})
endif()
find_program(HP_DPKG_DEB dpkg-deb)
find_program(HP_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(HP_DPKG_DEB AND HP_DPKG_SHLIBDEPS)
    add_test(NAME deb_package_installs_and_runs
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/checkdeb.sh ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
    set_tests_properties(deb_package_installs_and_runs PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()
# The Slurm templates (packaging/slurm/) at least parse; shellcheck them when it is installed.
foreach(script handprobe-array.sbatch handprobe-merge.sbatch submit.sh)
    add_test(NAME slurm_${script}_parses
             COMMAND bash -n ${PROJECT_SOURCE_DIR}/packaging/slurm/${script})
endforeach()
find_program(HP_SHELLCHECK shellcheck)
if(HP_SHELLCHECK)
    add_test(NAME slurm_shellcheck
             COMMAND ${HP_SHELLCHECK} handprobe-array.sbatch handprobe-merge.sbatch submit.sh
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/packaging/slurm)
endif()
