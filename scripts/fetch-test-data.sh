#!/usr/bin/env bash
# Fetches CGAL's demo meshes (Debian package libcgal-demo) into data/external/. Idempotent.
#   data/external/data/meshes/{hand,bunny00,elephant,sphere}.off
#   data/external/examples/Tetrahedral_remeshing/data/sphere.mesh, CGAL's Mesh_3 examples
set -euo pipefail
cd "$(dirname "$0")/.."
DEST=data/external
if [ -f "$DEST/data/meshes/hand.off" ] && [ -f "$DEST/examples/Tetrahedral_remeshing/data/sphere.mesh" ]; then
  exit 0
fi
mkdir -p "$DEST/pkg"
(cd "$DEST/pkg" && { ls libcgal-demo_*.deb >/dev/null 2>&1 || apt-get download libcgal-demo >/dev/null 2>&1 || \
  { apt-get update -qq && apt-get download libcgal-demo; }; })
dpkg -x "$DEST"/pkg/libcgal-demo_*.deb "$DEST/pkg/root"
DOC="$DEST/pkg/root/usr/share/doc/libcgal-dev"
tar -xzf "$DOC/data.tar.gz" -C "$DEST"
tar -xzf "$DOC/examples.tar.gz" -C "$DEST"
rm -rf "$DEST/pkg/root"
echo "fetched CGAL demo data into $DEST"
