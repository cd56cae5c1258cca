#!/usr/bin/env bash
# Remakes the seed corpora of tests/fuzz/corpus/<target>/ from the
# repository's scenes, tables and examples plus a few hand-made valid and
# invalid inputs (the formats are in each fuzz_<target>.c).  Needs a built
# rheocap (for the OFF meshes): RHEOCAP=build-h2/rheocap tests/fuzz/make_corpus.sh
# Seeds are small on purpose: libFuzzer grows its own corpus from them.
set -euo pipefail
cd "$(dirname "$0")/../.."
exe="${RHEOCAP:-build/rheocap}"
c=tests/fuzz/corpus
rm -rf "$c"
mkdir -p "$c"/{scene,eta_in,fit,off}

# --- scene: the file, then NUL-separated --set arguments -----------------
for f in data/scenes/*.ini tests/cli/scenes/*.ini tests/coupled/*.ini; do
  cp "$f" "$c/scene/$(echo "$f" | tr / _)"
done
s=$c/scene
printf '[box]\nnx=8\nny=8\nnz=8\n[fluid]\ntau=0.8\n[walls]\nvelocity=0.01\n[run]\nsteps=10\n\0walls.velocity=0.02\0box.nx=4' >"$s/set_two.bin"
printf '[box]\nnx=8\n[fluid]\n[walls]\nshear_rate=1e-4\n[run]\nstrain=2\ntransient_strain=1\n\0fluid.collision=trt\0fluid.magic=0.25' >"$s/set_trt.bin"
printf '[fluid]\n[run]\nsteps=100\n\0nosection\0.key=1\0box.=1\0box.nx\0box.nx=1=2' >"$s/set_malformed.bin"
printf '[box]\nnz=20\n[fluid]\n[walls]\nshear_rate=1e-3\nglued_layer=2\n[cells]\ncount=1\n[capsule]\nshape=sphere\nradius=3\nsubdivision=2\n[membrane]\ncapillary_number=0.1\n[run]\nstrain=1\n' >"$s/cells_glue.ini"
printf '[capsule]\nshape=ellipsoid\naxis_a=4\naxis_b=2\naxis_c=1\nsubdivision=2\n[membrane]\nbending_reference=flat\nbending_weights=uniform\n[squeeze]\ndelta_min=0.01\ndelta_max=0.2\n' >"$s/squeeze_small.ini"
printf '[box]\nnx = 16 ; comment\n  ny=16\n\n# hash comment\n[ fluid ]\ntau = 1e0\n[run]\nsteps = 1\n' >"$s/spacing_comments.ini"
printf '[output]\ndir = a b;c\nfields = velocity,density\n[box]\n' >"$s/string_values.ini"
printf '\xef\xbb\xbf[box]\r\nnx=4\r\n[fluid]\r\n[run]\r\nsteps=4\r\n' >"$s/bom_crlf.ini"

# --- eta_in: a table file ------------------------------------------------
cp tests/effmed/*.csv "$c/eta_in/"
cp data/eta_in/rbc_perpendicular_r6.csv data/eta_in/rbc_confined_r6.csv "$c/eta_in/"
e=$c/eta_in
printf 'ca,eta_in\n1e-3,2\n1e-2,1.5\n' >"$e/two_points.csv"
printf 'eta_in,chi,ca\n1,0,0.01\n2,0,0.1\n1.5,0.5,0.01\n2.5,0.5,1\n' >"$e/ragged_reordered.csv"
printf '# provenance\n\n ca , eta_in \n1e-300,1e300\n1e300,1e-300\n' >"$e/extremes.csv"
printf 'ca,eta_in\n1,2,\n' >"$e/trailing_comma.csv"

# --- fit: kind byte (0 hb, 1 yield, 2 contact, 3 powerlaw, 4 collapse),
#     the data CSV, NUL, the dE table, NUL, NUL-separated options --------
j=data/examples/jamming
fit() { # NAME KIND DATA TABLE [OPTIONS...]
  local out="$c/fit/$1" kind=$2 data=$3 table=$4; shift 4
  { printf "\\x0$kind"; cat "$data"; printf '\0'; [[ -n "$table" ]] && cat "$table"
    for o in "$@"; do printf '\0%s' "$o"; done; } >"$out"
}
fit hb 0 $j/hb.csv ""
fit hb_window 0 $j/hb.csv "" --window 1e-3:1 --weights relative
fit yield 1 $j/yield.csv ""
fit yield_phic 1 $j/yield.csv "" --phic 0.66
fit contact 2 $j/contact.csv $j/squeeze_dE.csv
fit contact_lattice 2 $j/contact.csv $j/squeeze_dE.csv --units lattice --dphi-exp=-1 --radius 9
fit powerlaw 3 $j/eta.csv "" --window 1e-2:10
# the harness skips inputs of more than 48 lines: every third row of flow.csv
awk 'NR <= 4 || (NR - 5) % 3 == 0' $j/flow.csv >"$c/flow_thin.csv"
fit collapse 4 "$c/flow_thin.csv" "" --degree 2
fit collapse_deg4 4 "$c/flow_thin.csv" ""
rm "$c/flow_thin.csv"
fit columns 0 $j/hb.csv "" --columns ca,sigma
# a campaign-like table: a text column, --where and --group
campaign='phi,ca,sigma,commit\n0.7,0.001,0.06,abc\n0.7,0.01,0.08,abc\n0.7,0.1,0.2,abc\n0.7,1,1.1,abc\n0.8,0.001,0.1,def\n0.8,0.01,0.13,def\n0.8,0.1,0.3,def\n0.8,1,1.5,def\n'
printf "\x00$campaign\0\0--where\0phi>=0.7\0--group\0phi" >"$c/fit/hb_where_group.bin"
printf "\x03$campaign\0\0--columns\0ca,sigma\0--where=commit!=abc\0--where\0ca<=1" >"$c/fit/powerlaw_where_text.bin"
printf '\x00ca,sigma\n1,2\n' >"$c/fit/hb_one_row.bin"
printf '\x04phi,ca,sigma\n0.5,1,1\n0.6,1,2\n0.7,1,3\n0.8,1,4\n' >"$c/fit/collapse_tiny.bin"
printf '\x02phi,sigma_y\n0.7,1\n0.8,2\n0.9,3\n\0# radius = 9\n# kappa_s = x\ndelta_r,dE\n0,0\n0.1,1\n0.2,2\n0.3,3\n' >"$c/fit/contact_bad_kappa.bin"

# --- off: a mesh file ------------------------------------------------------
for spec in "sphere 1" "rbc 2" "ellipsoid 1"; do
  set -- $spec
  "$exe" mesh --shape "$1" --subdivision "$2" --radius 3 --off "$c/off/$1.off" >/dev/null
done
o=$c/off
printf 'OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$o/tetra.off"
printf 'OFF 4 4 6\n# comment\n0 0 0\n1 0 0 # trailing\n0 1 0\n0 0 1\n3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n' >"$o/tetra_inward_inline.off"
printf 'OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n' >"$o/open.off"
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0.5 0 0\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$o/flat.off"
printf 'OFF\n4 4 0\n0 0 0\n1 0 nan\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$o/nan.off"
printf 'OFF\n4 4 0\n0 0 0\n1 0\n' >"$o/junk.off"
printf 'OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n4 0 2 1 3\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$o/quad.off"
echo "corpus: $(find "$c" -type f | wc -l) seeds in $c"
