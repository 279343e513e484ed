#!/bin/sh
# Where the CPU of fmpy's Model Exchange run of the default experiment goes, by shared object
# (perf record of the whole process, 999 samples a second). Run from the repository root:
#   sh docs/measurements/me_perf.sh [target/fmu/FibrePendulum.fmu]
# The recorded output: docs/measurements/model-exchange-profile.md.
set -e
data=$(mktemp)
perf record -q -F 999 -o "$data" .venv/bin/python -c \
  'import sys; from fmpy import simulate_fmu; simulate_fmu(sys.argv[1], fmi_type="ModelExchange")' \
  "${1:-target/fmu/FibrePendulum.fmu}" >/dev/null 2>&1
perf report -i "$data" --sort dso --stdio 2>/dev/null | grep -v '^#' | grep -v '^$' | head -12
rm -f "$data"
