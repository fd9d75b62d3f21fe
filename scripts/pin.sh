#!/bin/sh
# Re-pin what README line 2 installs: resolve the package with its test, window, web and plots extras in a
# throwaway virtual environment, with no constraints, and write every version it got to
# constraints.txt. Run it on purpose (a new dependency, a wanted upgrade), then run the suite and
# commit the file with what the upgrade needed; tests/test_constraints.py says when it is stale.
set -eu
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 -m venv "$tmp/venv"
"$tmp/venv/bin/python" -m pip install -q --disable-pip-version-check -e ".[test,window,web,plots]"
{
    echo "# What README line 2 installs (scripts/setup.sh: pip install -c constraints.txt), every version pinned"
    echo "# so a new release cannot turn main red without a commit. Written by scripts/pin.sh; do not edit by hand."
    echo "# The package's own dependency ranges (pyproject.toml) stay open for users."
    "$tmp/venv/bin/python" -m pip freeze --exclude-editable --disable-pip-version-check | LC_ALL=C sort -f
} > constraints.txt.new
mv constraints.txt.new constraints.txt
echo "pin: wrote constraints.txt ($(grep -c '==' constraints.txt) pins)"
