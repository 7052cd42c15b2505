#!/usr/bin/env bash
# Rewrites the shipped human model files from the builder (run after changing
# the human model; tests/human.rs checks that they are current), then the
# Pinocchio fixtures of their URDFs (needs the peer venv: PYTHON=...).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p humdyn-cli
H=target/release/humdyn
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
$H model human --height 1.75 --mass 70 --sex male -o models/human.toml
$H model export models/human.toml -o models/human.urdf 2>/dev/null
$H model human --height 1.75 --mass 70 --sex male --variant euler,rigid-spine -o "$tmp/human_euler_rigid.toml"
$H model export "$tmp/human_euler_rigid.toml" -o "$tmp/human_euler_rigid.urdf" 2>/dev/null
cp "$tmp/human_euler_rigid.urdf" models/human_euler_rigid.urdf
$H model picture models/human.toml -o docs/human-model.svg
$H model export models/osim_legs.osim -o models/osim_legs.urdf 2>/dev/null
if [ -n "${PYTHON:-}" ]; then
  "$PYTHON" tools/pin_fixtures.py --out crates/humdyn/tests/fixtures/pinocchio
fi
