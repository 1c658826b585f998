#!/usr/bin/env bash
# Creates the Python reference venv at <workspace>/.venv-pyref for the interop tests of
# steerfeel-style (scikit-learn PCA, scikit-fuzzy cmeans), the control checks and the FMU tests (FMPy).
# Idempotent: when the venv already has the pinned versions it returns in well under a second.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=".venv-pyref"
PY="${PYTHON:-python3.11}"
command -v "$PY" >/dev/null 2>&1 || PY=python3
# Pinned versions that exist on PyPI with wheels for CPython 3.11 (x86_64 Linux). fmpy 0.3.22: the
# newest that does not need numpy 2 (0.3.32 does).
PINS=(
  "numpy==1.26.4"
  "scipy==1.13.1"
  "scikit-learn==1.5.2"
  "scikit-fuzzy==0.5.0"
  "networkx==3.3"
  "packaging==24.2"
  "control==0.10.1"
  "fmpy==0.3.22"
)
STAMP="$VENV/.pins"
WANT="$(printf '%s\n' "${PINS[@]}")"
if [ -x "$VENV/bin/python" ] && [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$WANT" ]; then
  exit 0
fi
if [ ! -x "$VENV/bin/python" ]; then
  "$PY" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check "${PINS[@]}"
"$VENV/bin/python" -c "import sklearn, skfuzzy, control, packaging, fmpy"
printf '%s\n' "$WANT" > "$STAMP"
echo "setup-pyref: $VENV ready"
