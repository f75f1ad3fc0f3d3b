#!/usr/bin/env bash
# CTest's Blender.AddonRendersAMovingBody: the add-on in Debian's Blender, headless.
#   tests/blender/run.sh TERRELL_BINARY
# Blender's user folders point into a temporary directory, so the add-on is installed there and
# nobody's own Blender set-up is read or changed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
terrell=$(realpath "$1")
blender=${BLENDER:-blender}
if ! command -v "$blender" >/dev/null; then
  echo "FAIL: Blender is not installed; 'make setup-test' (as root) installs it" \
       "(apt-get install -y --no-install-recommends blender)" >&2
  exit 1
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/terrell-blender.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/scripts" "$work/config"
BLENDER_USER_SCRIPTS="$work/scripts" BLENDER_USER_CONFIG="$work/config" \
  "$blender" -b --factory-startup --python-exit-code 1 \
  --python "$here/test_addon.py" -- "$terrell" "$here/../../blender/render_terrell" "$work"
