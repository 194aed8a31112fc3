#!/usr/bin/env bash
# Regenerates capi/include/grasp_kernel.h from capi/src with cbindgen
# (the test capi/tests/header.rs fails while the committed header is stale).
set -euo pipefail
cd "$(dirname "$0")/.."
GK_WRITE_HEADER=1 cargo test --release -q -p grasp-capi --test header
echo "wrote capi/include/grasp_kernel.h"
