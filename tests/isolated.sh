#!/bin/sh
# Runs one test command with a temporary folder of its own: TMPDIR (which
# std::filesystem::temp_directory_path, gtest's TempDir and Python's tempfile
# read) and Open MPI's session folder base. Open MPI singletons and mpirun jobs
# that start and stop at once otherwise race on the shared session folder
# (/tmp/ompi.HOST.UID/jf.0/...), and two suites at once on each other's files.
# The folder is short (Unix socket paths in it are limited to 107 bytes) and
# removed afterwards.
dir=$(mktemp -d "${TMPDIR:-/tmp}/lf.XXXXXX") || exit 1
TMPDIR=$dir OMPI_MCA_orte_tmpdir_base=$dir PMIX_MCA_pmix_tmpdir_base=$dir
export TMPDIR OMPI_MCA_orte_tmpdir_base PMIX_MCA_pmix_tmpdir_base
"$@"
rc=$?
rm -rf "$dir"
exit $rc
