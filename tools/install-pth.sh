#!/usr/bin/env bash
# Makes `import polyellipsoid` work in YADE scripts and /usr/bin/python3 without any variable set:
# a .pth file naming this checkout's py/ folder, in the system site folder (root) or the user's.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
py=/usr/bin/python3
if [ "$(id -u)" -eq 0 ]; then
  site=$($py -c 'import site; print(site.getsitepackages()[0])')
else
  site=$($py -c 'import site; print(site.getusersitepackages())')
fi
mkdir -p "$site"
echo "$top/py" > "$site/polyellipsoid.pth"
