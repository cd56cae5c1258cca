#!/usr/bin/env bash
# Plots of the single-cell tables (docs/eta_in.md), from the predict tables
# in data/eta_in (per effective volume fraction):
#   docs/plots/eta_in.png              eta_in(Ca), both orientations, r = 9 and
#                                      r = 6 (fig_singlecell_visc a)
#   docs/plots/eta_in_confined.png     eta_in(Ca, chi) per confinement at r = 9,
#                                      the default table (fig_visc_sc_conf)
#   docs/plots/eta_in_confined_r6.png  the same at r = 6
# Needs gnuplot (scripts/setup.sh --plots).
set -euo pipefail
cd "$(dirname "$0")/.."
d=data/eta_in
gnuplot <<GP
set terminal pngcairo size 760,520 font ",11"
set datafile separator ","
set logscale x
set xlabel "bare capillary number Ca"
set ylabel "intrinsic viscosity {/Symbol h}_{in} (per effective {/Symbol f})"
set key top right
set grid
set output "docs/plots/eta_in.png"
set title "one RBC, walls at H = 8r (chi = 0.25)"
plot "$d/rbc_perpendicular_r9.csv" every ::1 using 1:2 with linespoints pt 7 lc 1 title "perpendicular, r = 9", \
     "$d/rbc_inplane_r9.csv" every ::1 using 1:2 with linespoints pt 5 lc 2 title "in the shear plane, r = 9", \
     "$d/rbc_perpendicular_r6.csv" every ::1 using 1:2 with linespoints pt 6 dt 2 lc 1 title "perpendicular, r = 6", \
     "$d/rbc_inplane_r6.csv" every ::1 using 1:2 with linespoints pt 4 dt 2 lc 2 title "in the shear plane, r = 6", \
     2.5 with lines dt 3 lc rgb "gray" title "rigid sphere (Einstein)"
GP
# one data block per chi for each confined plot
confined() { # table output title
  local tmp plots=""
  tmp=$(mktemp -d)
  grep -v '^#' "$1" | tail -n +2 | awk -F, -v t="$tmp" '{print > (t "/chi_" $2 ".csv")}'
  for f in $(ls "$tmp"/chi_*.csv | sort -t_ -k2 -g); do
    chi=$(basename "$f" .csv | sed 's/chi_//')
    plots="$plots \"$f\" using 1:3 with linespoints title sprintf(\"{/Symbol c} = %.3g\", $chi),"
  done
  gnuplot <<GP
set terminal pngcairo size 760,520 font ",11"
set datafile separator ","
set logscale xy
set xlabel "bare capillary number Ca"
set ylabel "intrinsic viscosity {/Symbol h}_{in} (per effective {/Symbol f})"
set key outside right
set grid
set output "$2"
set title "$3"
plot $plots 2.5*(x/1e-3)**(-0.5) with lines dt 3 lc rgb "gray" title "Ca^{-0.5}"
GP
  rm -rf "$tmp"
}
confined $d/rbc_confined_r9.csv docs/plots/eta_in_confined.png "one RBC between walls, chi = 2r/H (r = 9)"
confined $d/rbc_confined_r6.csv docs/plots/eta_in_confined_r6.png "one RBC between walls, chi = 2r/H (r = 6)"
echo "docs/plots/eta_in.png docs/plots/eta_in_confined.png docs/plots/eta_in_confined_r6.png written"
