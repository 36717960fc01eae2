#!/bin/bash
# Structural limits of the public problem interface (docs/problems.md): at most 12 virtual
# functions in core/problem.hpp.
set -euo pipefail
root=${1:?usage: check_structure.sh SOURCE_DIR}
virtuals=$(grep -cE '^\s*virtual ' "$root/core/problem.hpp")
if (( virtuals > 12 )); then
  echo "core/problem.hpp declares $virtuals virtual functions (at most 12)" >&2
  exit 1
fi
echo "core/problem.hpp: $virtuals virtual functions"
