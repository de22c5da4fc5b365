#!/usr/bin/env bash
# Installs what the `long` test long.paraview_render needs beyond scripts/install-deps.sh:
# ParaView (pvbatch), a virtual X server to render in, and PIL to check the image. Large, so
# not part of CI. Idempotent, as install-deps.sh is, which it runs with these packages added.
set -euo pipefail
exec "$(dirname "$0")/install-deps.sh" paraview xvfb xauth python3-pil
