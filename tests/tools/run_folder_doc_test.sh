#!/usr/bin/env bash
# docs/reference/run-folder.md names every field a flight writes: report.json's top-level keys
# (of an in-process and an LCM flight) and the CSV files' columns.
#   run_folder_doc_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
src=$1 bin=$2 work=$3
fail() { echo "FAILED: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
"$bin/tools/airtube-fly" --route "$src/tools/routes/short_test.toml" --out "$work/in-process" \
  --no-plots --quiet >/dev/null
"$src/tools/launch" --bin-dir "$bin" --route "$src/tools/routes/short_test.toml" --insecure \
  --out "$work/lcm" --no-plots --quiet >/dev/null 2>&1 || fail "the LCM flight"
python3 - "$src/docs/reference/run-folder.md" "$work/in-process" "$work/lcm" <<'PY'
import csv, json, sys
page = open(sys.argv[1]).read()
missing = []
for run in sys.argv[2:]:
    for key in json.load(open(f"{run}/report.json")):
        if f"`{key}`" not in page:
            missing.append(f"report.json {key}")
    for name in ("trajectory.csv", "reference.csv"):
        for column in next(csv.reader(open(f"{run}/{name}"))):
            if f"`{column}`" not in page:
                missing.append(f"{name} {column}")
if missing:
    sys.exit("FAILED: docs/reference/run-folder.md does not name: " + ", ".join(sorted(set(missing))))
print("run_folder_doc_test: every field of report.json and the CSV files is named")
PY
