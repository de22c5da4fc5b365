#!/usr/bin/env bash
# Installs what the `long` tests long.paraview_render and long.paraview_fem_series need beyond
# scripts/install-deps.sh: ParaView (pvbatch) with its Python modules (paraview.simple, in a
# package of their own), a virtual X server to render in, and PIL to check the image. Large, so
# not part of CI. Idempotent, as install-deps.sh is, which it runs with these packages added.
set -euo pipefail
exec "$(dirname "$0")/install-deps.sh" paraview python3-paraview xvfb xauth python3-pil
