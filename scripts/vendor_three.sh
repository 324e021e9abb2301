#!/usr/bin/env bash
# Rebuilds src/report/assets/three.min.js, the part of three.js that report.html inlines: the
# classes the report's viewer uses, bundled by esbuild into one script that defines `THREE`
# (tree-shaken, minified, licence comments kept). Needs Node.js and npm; run it to move to
# another three.js release, then commit the result.
set -euo pipefail
THREE_VERSION=0.187.0
ESBUILD_VERSION=0.28.2
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
npm init -y >/dev/null
npm install --silent --no-audit --no-fund "three@$THREE_VERSION" "esbuild@$ESBUILD_VERSION"
cat > entry.js <<'JS'
export {
  Scene, PerspectiveCamera, WebGLRenderer, Color, BoxGeometry, SphereGeometry, CylinderGeometry, Mesh,
  MeshBasicMaterial, LineBasicMaterial, BufferGeometry, Float32BufferAttribute, Line, LineSegments,
  EdgesGeometry, GridHelper, Vector3, Group, Quaternion, Matrix4
} from 'three';
export { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
JS
npx esbuild entry.js --bundle --minify --format=iife --global-name=THREE --legal-comments=inline \
    --outfile="$repo/src/report/assets/three.min.js"
cp node_modules/three/LICENSE "$repo/src/report/assets/three.LICENSE"
echo "three.js $THREE_VERSION bundled into src/report/assets/three.min.js"
