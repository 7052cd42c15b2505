#!/usr/bin/env bash
# inverse_vs_opensim.sh -- the figures of docs/inverse.md: humdyn's inverse
# dynamics of the public walking trial against OpenSim's, on the subject's
# OpenSim model (OpenSim's signal path) and on the humdyn human scaled to
# the subject's segment lengths and to height and mass only.
#
# Usage: tools/inverse_vs_opensim.sh [DATA_DIR]
#   DATA_DIR defaults to ../shared/data/opensim-gait10dof beside the
#   repository. Writes docs/inverse-vs-opensim-{subject,scaled,height}.svg.
set -euo pipefail
cd "$(dirname "$0")/.."
D=${1:-../shared/data/opensim-gait10dof}
cargo build --release -q -p humdyn-cli
H=target/release/humdyn
OUT=$(mktemp -d)
common=("$D/subject01_walk_IK.mot" --grf "$D/subject01_walk_grf.mot" --filter opensim --compare "$D/subject01_walk_ID.sto")
$H inverse "${common[@]}" --model "$D/subject01.osim" -o "$OUT/subject" > /dev/null
$H inverse "${common[@]}" --height 1.80 --mass 72.6 --scale-to "$D/subject01.osim" -o "$OUT/scaled" > /dev/null
$H inverse "${common[@]}" --height 1.80 --mass 72.6 -o "$OUT/height" > /dev/null
for k in subject scaled height; do
    cp "$OUT/$k/comparison.svg" "docs/inverse-vs-opensim-$k.svg"
done
rm -r "$OUT"
echo "wrote docs/inverse-vs-opensim-{subject,scaled,height}.svg"
