#!/bin/bash
# Create benchmarks/.pysph-venv with PySPH in it, for benchmarks/bench_pysph.py.
#
#     bash benchmarks/pysph/setup_venv.sh          # from anywhere
#
# Reuses the venv when `import pysph` already works in it; otherwise (re)creates it from scratch
# (a partly set-up venv may hold a broken pip) and pip-installs PySPH, which builds from source
# (Cython + C++ with OpenMP, about 4 minutes on 2 cores; needs a C++ compiler with -fopenmp).
# Env: PYTHON (interpreter for the venv, default python3), PYSPH_SPECS (the pip requirements tried
# in turn until one builds, default "pysph pysph==1.0b2 pysph==1.0b1").
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
VENV=$(dirname "$HERE")/.pysph-venv
PY=$VENV/bin/python
SPECS=${PYSPH_SPECS:-"pysph pysph==1.0b2 pysph==1.0b1"}

pysph_version() {
    "$PY" -c "import pysph; print(pysph.__version__)" 2>/dev/null
}

if [ -x "$PY" ] && version=$(pysph_version); then
    echo "PySPH $version already installed in $VENV"
    exit 0
fi

echo "creating $VENV"
"${PYTHON:-python3}" -m venv --clear "$VENV"

for spec in $SPECS; do
    echo "installing $spec into $VENV (builds from source, takes minutes)"
    if nice "$PY" -m pip install "$spec"; then
        version=$(pysph_version) && break
    fi
    echo "$spec did not install; trying the next one" >&2
    version=
done

if [ -z "$version" ]; then
    echo "PySPH could not be installed into $VENV (tried: $SPECS)" >&2
    exit 1
fi
echo "PySPH $version installed in $VENV"
