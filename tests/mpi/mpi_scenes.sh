#!/usr/bin/env bash
# mpi_scenes.sh MODE RHEOCAP SAME FOLD SCENES OUT MPIRUN...   (ctest label mpi)
#   shear|periodic|poiseuille: the scene on 1-4 ranks and several process
#     grids (shear also without mpirun); summary.json, run.h5 and
#     checkpoint.h5 must be bitwise those of one rank (rc_mpi_same)
#   hybrid: 2 ranks x 2 OpenMP threads against 1 rank x 1 thread
#   guard: an unstable scene on 1, 2, 4 ranks: exit 3 at the same step,
#     the same line, the checkpoint kept
#   restart: 2 ranks stop at step 175 (odd), 3 and 1 ranks continue to
#     300; both must be bitwise the uninterrupted run on 1 rank; the serial
#     build continues it too (the seal's CRC, combined from the ranks'
#     shares, is the whole file's); a copy with 4 bytes overwritten in the
#     middle (rank 1's share of the CRC on 3 ranks) is refused on 3 ranks:
#     exit 2, one line
#   refuse: bad rank counts and grids, a 4-point stencil reaching past a
#     thin subdomain: exit 2 with one line
#   squeeze: the fluid-free [squeeze] scene on 1, 2, 3 ranks: contact.csv
#     and summary.json bitwise those of one rank, no other files; the
#     serial build's contact.csv numbers the same
#   cells: one RBC across the cuts and the periodic wrap on 1-4 ranks and
#     grids (2-, 3- and 4-point stencils), bitwise those of one rank, and
#     its trajectory bitwise that of the serial build ($RHEOCAP_SERIAL);
#     a capsule across the x and z wraps of a periodic box
#   multi: eighteen capsules with pair and wall repulsion and glued
#     layers, the same, and threaded on one rank; twelve on 3 ranks with
#     cuts balanced for the cells and with even cuts, both bitwise 1 rank;
#     54 in a long box on 4 ranks, each moving only the cells near it and
#     refreshing the others (under 60 % kept on rank 0), bitwise 1 rank;
#     the force doubles 2 ranks send on 27 spheres (bench mpi --scene)
#   cells_restart: a cell scene stopped on P ranks continues on others,
#     bitwise the uninterrupted run; a serial build's checkpoint continues
#     on 3 ranks with the serial trajectory; a restart cuts the box for
#     the checkpoint's cells (another cut than the first run's), bitwise
#   signal: SIGUSR1 to mpirun stops 2 ranks at one sample (exit 4, one
#     line, a checkpoint); the checkpoint continues on 3 ranks bitwise the
#     uninterrupted run on 1 rank
#   cells_guard: a cell scene's guards (the glue lag, the pair guard, the
#     fluid's velocity check with cells, the triangle check on a packing
#     with two inverted triangles made by FOLD, rc_fold_cells) stop 1, 2
#     and 4 ranks at the same step, exit 3, one line, the checkpoint kept;
#     the pair guard and the glue lag also with cells far from a rank
set -uo pipefail
mode=$1 rheocap=$2 same=$3 fold=$4 scenes=$5 out=$6
shift 6
mpirun=("$@")
rm -rf "$out"
mkdir -p "$out"
fail=0
run() { # NP DIR [args...]
  local np=$1 dir=$2
  shift 2
  nice -n 10 "${mpirun[@]}" -np "$np" "$rheocap" run "$@" -o "$out/$dir" -q >"$out/$dir.log" 2>&1
  local rc=$?
  if ((rc != 0)); then
    echo "FAIL: np=$np $* exited $rc:"; cat "$out/$dir.log"; fail=1
  fi
}
compare() {
  if ! "$same" "$out/$1" "$out/$2"; then fail=1; fi
}
# The serial build against the MPI one: the trajectory (populations, the
# cells, every time-series column the cells make) must be the same bits;
# the lattice sums (wall stress, profiles, mass) are exact sums under MPI
# and rounded double sums in the serial build, so they may differ in the
# last bits and are left out.
serial_same() { # SCENE [REF]   (REF: the 1-rank run, default ref)
  local scene=$scenes/$1.ini ref=${2:-ref}
  local serial=${RHEOCAP_SERIAL:-}
  if [[ -z $serial || ! -x $serial ]]; then
    echo "serial comparison skipped: no serial binary (RHEOCAP_SERIAL='$serial')"
    return
  fi
  if ! nice -n 10 "$serial" run "$scene" -o "$out/serial_$ref" -q >"$out/serial_$ref.log" 2>&1; then
    echo "FAIL: the serial build:"; cat "$out/serial_$ref.log"; fail=1; return
  fi
  trajectory_same "$ref" "serial_$ref"
}
trajectory_same() { # DIR_A DIR_B
  local only=() p
  for p in lattice/populations cells/ snapshots/ timeseries/step timeseries/strain timeseries/sp_ \
           timeseries/taylor timeseries/incl timeseries/phase timeseries/max_node \
           timeseries/volume timeseries/glue; do
    only+=(--only "$p")
  done
  if ! "$same" "${only[@]}" "$out/$1" "$out/$2"; then fail=1; fi
}
# A guard trip: exit 3 on every rank count, one line, a checkpoint; the
# same line (so the same step) once the rank count is taken out of it.
guard_same() { # NAME SCENE ARGS...
  local name=$1 scene=$2 np rc
  shift 2
  for np in 1 2 4; do
    local d=$out/$name$np
    nice -n 10 "${mpirun[@]}" -np "$np" "$rheocap" run "$scene" "$@" -o "$d" -q >"$d.log" 2>&1
    rc=$?
    grep '^rheocap:' "$d.log" | sed -e "s|$d/||" -e 's/; all [0-9]* ranks stopped at this step//' >"$d.line"
    if ((rc != 3)) || [[ $(wc -l <"$d.line") != 1 ]] || [[ ! -f $d/checkpoint.h5 ]]; then
      echo "FAIL: $name np=$np: exit $rc (want 3), one line and a checkpoint:"; cat "$d.log"; fail=1
    fi
    if ((np > 1)) && ! grep -q "all $np ranks stopped" "$d.log"; then
      echo "FAIL: $name np=$np: the line does not say that all ranks stopped:"; cat "$d.log"; fail=1
    fi
  done
  for np in 2 4; do
    if ! cmp -s "$out/${name}1.line" "$out/$name$np.line"; then
      echo "FAIL: $name np=$np says another line:"; cat "$out/${name}1.line" "$out/$name$np.line"; fail=1
    fi
  done
  echo "$name stop line: $(cat "$out/${name}1.line")"
}
# A refused run: exit 2 on NP ranks, one line holding WANT.
expect2() { # NAME NP WANT-IN-LINE ARGS...
  local name=$1 np=$2 want=$3
  shift 3
  nice -n 10 "${mpirun[@]}" -np "$np" "$rheocap" run "$@" -o "$out/$name" -q >"$out/$name.log" 2>&1
  local rc=$? lines
  lines=$(wc -l <"$out/$name.log")
  if ((rc != 2)) || ((lines != 1)) || ! grep -q -- "$want" "$out/$name.log"; then
    echo "FAIL: $name: exit $rc (want 2), $lines lines (want 1), '$want' in:"
    cat "$out/$name.log"; fail=1
  else
    echo "ok: $name: $(cat "$out/$name.log")"
  fi
}
# A run stopped at step STOP on one grid, continued on others: each
# continuation bitwise the uninterrupted 1-rank run.
restart_same() { # NAME SCENE STOP FIRST CONT...   (np:dims each)
  local name=$1 scene=$scenes/$2.ini stop=$3 first=$4 g
  shift 4
  run 1 "${name}whole" "$scene"
  run "${first%%:*}" "${name}first" "$scene" --set run.steps="$stop" --set parallel.dims="${first#*:}"
  for g in "$@"; do
    run "${g%%:*}" "${name}cont${g%%:*}" "$scene" --set parallel.dims="${g#*:}" \
      --restart "$out/${name}first/checkpoint.h5"
    compare "${name}whole" "${name}cont${g%%:*}"
  done
}
identity() { # SCENE GRID...   (GRID = np:dims)
  local scene=$scenes/$1.ini
  shift
  run 1 ref "$scene"
  for g in "$@"; do
    local np=${g%%:*} dims=${g#*:}
    run "$np" "np${np}_${dims//,/}" "$scene" --set "parallel.dims=$dims"
    compare ref "np${np}_${dims//,/}"
  done
}
case "$mode" in
  shear)
    identity shear 1:1,1,1 2:2,1,1 2:1,1,2 3:3,1,1 3:1,1,3 4:2,2,1 4:1,2,2 4:4,1,1 2:auto 4:auto
    # the MPI build started without mpirun: a plain process, one rank
    if ! nice -n 10 "$rheocap" run "$scenes/shear.ini" -o "$out/plain" -q >"$out/plain.log" 2>&1; then
      echo "FAIL: without mpirun:"; cat "$out/plain.log"; fail=1
    fi
    compare ref plain ;;
  periodic)
    identity periodic 2:1,2,1 3:1,1,3 4:2,1,2 4:1,4,1 ;;
  poiseuille)
    identity poiseuille 2:1,1,2 3:3,1,1 4:1,2,2 ;;
  hybrid)
    # threads inside ranks: 32^3 gives each of 2 ranks 16 384 sites, where
    # the lattice starts threading (2 per rank here)
    s=$scenes/shear.ini
    big=(--set box.nx=32 --set box.ny=32 --set box.nz=32 --set run.steps=200)
    OMP_NUM_THREADS=1 run 1 t1 "$s" "${big[@]}"
    OMP_NUM_THREADS=2 run 2 t2x2 "$s" "${big[@]}" --set parallel.dims=1,2,1
    grep -q '"threads":.*2' "$out/t2x2/summary.json" || { echo "FAIL: t2x2 ran without threads"; fail=1; }
    compare t1 t2x2 ;;
  guard)
    # a tripped guard stops every rank at the same step, exit 3, with the
    # line of one rank (the serial lattice's words) and the last checkpoint
    guard_same g "$scenes/../../cli/scenes/unstable.ini" ;;
  restart)
    restart_same "" shear 175 2:1,1,2 3:3,1,1 1:1,1,1
    serial=${RHEOCAP_SERIAL:-}
    if [[ -n $serial && -x $serial ]]; then
      nice -n 10 "$serial" run "$scenes/shear.ini" --restart "$out/first/checkpoint.h5" \
        -o "$out/contserial" -q >"$out/contserial.log" 2>&1 ||
        { echo "FAIL: the serial build refused a 2-rank checkpoint:"; cat "$out/contserial.log"; fail=1; }
      trajectory_same whole contserial
    else
      echo "serial restart skipped: no serial binary (RHEOCAP_SERIAL='$serial')"
    fi
    bad=$out/damaged.h5
    cp "$out/first/checkpoint.h5" "$bad"
    printf '\xff\xff\xff\xff' | dd of="$bad" bs=1 seek=$(($(stat -c %s "$bad") / 2)) conv=notrunc status=none
    expect2 contbad 3 "damaged: the contents' CRC-32" "$scenes/shear.ini" --restart "$bad" ;;
  refuse)
    s=$scenes/shear.ini
    expect2 thin_auto 3 "smallest allowed" "$s" --set box.nx=4 --set box.ny=4 --set box.nz=4
    expect2 thin_dims 2 "smallest allowed subdomain is 2" "$s" --set parallel.dims=1,1,2 --set box.nz=3
    expect2 grid_product 2 "makes 3 subdomains" "$s" --set parallel.dims=3,1,1
    expect2 bad_dims 1 "three positive integers" "$s" --set parallel.dims=2,0
    # a 4-point stencil reaches 3 sites past the first one: 2-site subdomains are too thin
    expect2 stencil4_thin 4 "reaches 3 sites past a subdomain" "$scenes/cells.ini" \
      --set ibm.stencil=4 --set box.nx=8 --set parallel.dims=4,1,1
    ;;
  squeeze)
    sq="$scenes/../../../data/scenes/squeeze.ini"
    sqargs=(--set squeeze.points=5 --set capsule.subdivision=6 --set squeeze.delta_max=0.1)
    for np in 1 2 3; do run "$np" sq$np "$sq" "${sqargs[@]}"; done
    serial=${RHEOCAP_SERIAL:-}
    dirs=(sq2 sq3)
    if [[ -n $serial && -x $serial ]]; then
      nice -n 10 "$serial" run "$sq" "${sqargs[@]}" -o "$out/sq_serial" -q >"$out/sq_serial.log" 2>&1 ||
        { echo "FAIL: serial squeeze:"; cat "$out/sq_serial.log"; fail=1; }
      dirs+=(sq_serial)
    fi
    for d in "${dirs[@]}"; do
      # the serial binary may be of another commit: its first line (the
      # commit) and its summary are not compared, its numbers are
      if [[ $d == sq_serial ]]; then
        cmp -s <(tail -n +2 "$out/sq1/contact.csv") <(tail -n +2 "$out/$d/contact.csv")
      else
        cmp -s "$out/sq1/contact.csv" "$out/$d/contact.csv" && compare sq1 "$d"
      fi || { echo "FAIL: $d differs from 1 rank's"; fail=1; }
    done
    ls "$out/sq2" | grep -vqxE 'contact.csv|summary.json' && { echo "FAIL: extra files in sq2: $(ls "$out/sq2")"; fail=1; }
    ((fail == 0)) && echo "ok: squeeze on 1, 2, 3 ranks (and serial): the same contact.csv and summary.json"
    ;;
  cells)
    identity rbc_cross 1:1,1,1 2:2,1,1 2:1,1,2 3:3,1,1 3:1,1,3 4:2,2,1 4:1,2,2 4:4,1,1
    serial_same rbc_cross
    # the MPI build without mpirun: one rank, the same bits
    if ! nice -n 10 "$rheocap" run "$scenes/rbc_cross.ini" -o "$out/plain" -q >"$out/plain.log" 2>&1; then
      echo "FAIL: without mpirun:"; cat "$out/plain.log"; fail=1
    fi
    compare ref plain
    # the general stencils (3 and 4 points: a wider velocity halo), and the
    # per-node velocity a few points ask for (cells.ini) rather than the field
    for st in 3 4; do
      run 1 "ref_s$st" "$scenes/rbc_cross.ini" --set ibm.stencil=$st --set run.steps=60
      run 3 "np3_s$st" "$scenes/rbc_cross.ini" --set ibm.stencil=$st --set run.steps=60 \
        --set parallel.dims=1,3,1
      compare "ref_s$st" "np3_s$st"
    done
    run 1 sparse1 "$scenes/cells.ini"
    run 4 sparse4 "$scenes/cells.ini" --set parallel.dims=2,1,2
    compare sparse1 sparse4
    # no walls: the cell across the periodic z wrap and the z cuts there
    run 1 per1 "$scenes/cell_periodic.ini"
    for g in 1,1,4 2,1,2; do
      run 4 "per_${g//,/}" "$scenes/cell_periodic.ini" --set parallel.dims=$g
      compare per1 "per_${g//,/}"
    done
    serial_same cell_periodic per1 ;;
  multi)
    identity multi 1:1,1,1 2:1,1,2 3:1,1,3 4:2,1,2 4:1,4,1
    serial_same multi
    # 19 800 sites on one rank: the lattice and the velocity field threaded
    OMP_NUM_THREADS=2 run 1 omp2 "$scenes/multi.ini"
    grep -q '"threads":.*2' "$out/omp2/summary.json" || { echo "FAIL: omp2 ran without threads"; fail=1; }
    compare ref omp2
    # x cuts balanced for the cells ([parallel] balance = cells, the
    # default): 12 capsules, cut at 8 16 where even cuts are 10 20; both
    # bitwise one rank
    m=$scenes/multi.ini
    run 1 bal1 "$m" --set cells.count=12
    run 3 bal3 "$m" --set cells.count=12 --set parallel.dims=3,1,1
    run 3 even3 "$m" --set cells.count=12 --set parallel.dims=3,1,1 --set parallel.balance=even
    grep -q '^  x cut at 10 20 of 30$' "$out/even3.log" ||
      { echo "FAIL: even cuts not at 10 20:"; grep 'cut at' "$out/even3.log"; fail=1; }
    if ! grep -q '^  x cut at [0-9 ]* of 30 (balanced' "$out/bal3.log" ||
      grep -q '^  x cut at 10 20 of' "$out/bal3.log"; then
      echo "FAIL: balanced cuts are the even ones:"; grep 'cut at' "$out/bal3.log"; fail=1
    fi
    compare bal1 bal3
    compare bal1 even3
    # each rank moves only the cells near it and refreshes the others from
    # their owners: 54 capsules in a box 90 long on 4 ranks cut in x, a
    # small skin (refreshes every few steps); rank 0 keeps under 60 % of
    # the cells, and the run is bitwise one rank
    long=(--set box.nx=90 --set cells.count=54 --set parallel.near_skin=0.25)
    run 1 near1 "$m" "${long[@]}"
    run 4 near4 "$m" "${long[@]}" --set parallel.dims=4,1,1
    compare near1 near4
    nref=$(grep -o '"cell_refreshes":[[:space:]]*[0-9]*' "$out/near4/summary.json" | grep -o '[0-9]*$')
    kept=$(grep -o '"cells_kept_rank0":[[:space:]]*[0-9.e-]*' "$out/near4/summary.json" | sed 's/.*:[[:space:]]*//')
    echo "near cells: ${nref:-?} refreshes, rank 0 kept ${kept:-?} of the cells"
    if [[ -z $nref || -z $kept ]] || ((nref < 10)) || ! awk -v k="$kept" 'BEGIN {exit !(k < 0.6)}'; then
      echo "FAIL: near cells: too few refreshes or every cell kept"; fail=1
    fi
    # each cell's forces go only to the ranks that spread it: 27 spheres of
    # 812 nodes in three layers on 2 ranks cut in z, where only the middle
    # layer (9 cells, owned by rank 1) reaches the other rank's sites:
    # 9 x 812 x 3 doubles a step, where an allgather sends 27 x 812 x 3
    nice -n 10 "$rheocap" bench mpi --scene "$scenes/multi.ini" --set box.nx=30 --set box.ny=30 \
      --set cells.count=27 --set capsule.subdivision=9 --set capsule.radius=4.45 --steps 2 \
      >"$out/route.log" 2>&1 || { echo "FAIL: bench mpi --scene:"; cat "$out/route.log"; fail=1; }
    sent=$(awk '$1 == "np2_cells_force_doubles_sent_per_step" {print $2}' "$out/route.log")
    gather=$(awk '$1 == "np2_cells_force_doubles_allgather_per_step" {print $2}' "$out/route.log")
    if [[ $sent != 21924 || $gather != 65772 ]]; then
      echo "FAIL: routed forces: sent '$sent' (expected 21924), an allgather's '$gather' (65772)"
      fail=1
    fi ;;
  cells_restart)
    # odd step (75), the single RBC; even step (60) with glue, repulsion
    restart_same r rbc_cross 75 2:2,1,1 3:1,1,3
    restart_same m multi 60 3:1,3,1 2:1,1,2 1:1,1,1
    # a restart cuts for where the cells are in its checkpoint: the RBC
    # has moved about 5 l.u. along x by step 600, so the x cut moves
    # (4 at the start, 7 after), and the continuation stays bitwise
    r=$scenes/rbc_cross.ini
    ra=(--set output.every=100 --set output.checkpoint_every=600)
    run 1 bwhole "$r" "${ra[@]}" --set run.steps=700
    run 2 bfirst "$r" "${ra[@]}" --set run.steps=600 --set parallel.dims=2,1,1
    run 2 bcont "$r" "${ra[@]}" --set run.steps=700 --set parallel.dims=2,1,1 \
      --restart "$out/bfirst/checkpoint.h5"
    c0=$(grep '^  x cut at' "$out/bfirst.log"); c1=$(grep '^  x cut at' "$out/bcont.log")
    if [[ -z $c0 || -z $c1 || ${c0%% of*} == "${c1%% of*}" ]]; then
      echo "FAIL: the restart's cut is not the checkpoint's: '$c0' then '$c1'"; fail=1
    fi
    compare bwhole bcont
    m=$scenes/multi.ini
    # forces held for 2 steps, on 3 ranks
    run 1 held1 "$m" --set cells.force_every=2
    run 3 held3 "$m" --set cells.force_every=2 --set parallel.dims=3,1,1
    compare held1 held3
    # a checkpoint of the serial build continues on 3 ranks with its trajectory
    serial=${RHEOCAP_SERIAL:-}
    if [[ -n $serial && -x $serial ]]; then
      for d in swhole sfirst; do
        a=(); [[ $d == sfirst ]] && a=(--set run.steps=60)
        nice -n 10 "$serial" run "$m" "${a[@]}" -o "$out/$d" -q >"$out/$d.log" 2>&1 ||
          { echo "FAIL: the serial build ($d):"; cat "$out/$d.log"; fail=1; }
      done
      run 3 scont3 "$m" --set parallel.dims=3,1,1 --restart "$out/sfirst/checkpoint.h5"
      trajectory_same swhole scont3
    else
      echo "serial restart skipped: no serial binary (RHEOCAP_SERIAL='$serial')"
    fi ;;
  cells_guard)
    # glued cells lag their wall too far (a guard on the replicated cells)
    guard_same glue "$scenes/multi.ini" --set walls.glue_stiffness=1.5 --set output.checkpoint_every=10
    # two cells' nodes closer than the pair guard (at step 104): each rank has only its own
    # cells' pairs, the line must still be the one-rank run's
    guard_same pairs "$scenes/multi.ini" --set cells.pair_guard=0.97 --set run.steps=300 \
      --set output.checkpoint_every=10
    # the same two guards with cells far from a rank (54 capsules in a box
    # 90 long, cut in x; each rank keeps only its near cells): the pair
    # guard's line needs every cell's pairs again, the glue's every
    # glued cell's spring
    long=(--set box.nx=90 --set cells.count=54 --set parallel.near_skin=0.25)
    guard_same longpairs "$scenes/multi.ini" "${long[@]}" --set cells.pair_guard=0.97 \
      --set run.steps=300 --set output.checkpoint_every=10
    guard_same longglue "$scenes/multi.ini" "${long[@]}" --set walls.glue_stiffness=1.5 \
      --set output.checkpoint_every=10
    # an inverted triangle in cells 5 and 17 (ranks 1 and 3 of 4, 0 and 1 of 2): each rank
    # checks its own cells, the lowest failing cell (5) over the ranks is named; soft area
    # and volume moduli, so that the fluid's guards do not trip first
    nice -n 10 "${mpirun[@]}" -np 1 "$rheocap" pack "$scenes/multi.ini" -o "$out/pack" -q \
      --set cells.placement=random --set capsule.radius=4 >"$out/pack.log" 2>&1 &&
      "$fold" "$out/pack/packing.h5" "$out/folded" 5,17 0.5 ||
      { echo "FAIL: the folded packing:"; cat "$out/pack.log"; fail=1; }
    guard_same fold "$scenes/multi.ini" --set cells.placement=file \
      --set cells.file="$out/folded/packing.h5" --set capsule.radius=4 --set run.steps=40 \
      --set output.every=5 --set output.checkpoint_every=5 --set membrane.kappa_alpha=0.01 \
      --set membrane.kappa_a=0.01 --set membrane.kappa_v=0.01 --set membrane.capillary_number=1
    if ! grep -q "triangle check tripped at step 10, cell 5:" "$out/fold1.line"; then
      echo "FAIL: fold: not the triangle check on cell 5 at step 10:"; cat "$out/fold1.line"; fail=1
    fi
    # a membrane far too soft: the fluid's velocity check, with the cells' advice
    guard_same soft "$scenes/rbc_cross.ini" --set membrane.capillary_number=500 \
      --set walls.shear_rate=0.009 --set run.steps=600 --set output.checkpoint_every=50 ;;
  signal)
    sets=(--set output.every=200 --set output.checkpoint_every=0 --set output.fields=none)
    d=$out/sig
    nice -n 10 "${mpirun[@]}" -np 2 "$rheocap" run "$scenes/shear.ini" --set run.steps=100000000 \
      "${sets[@]}" -o "$d" >"$d.log" 2>&1 &
    pid=$!
    # a signal during the set-up kills (nothing to stop cleanly yet): wait
    # for the first progress line, printed from the time loop
    for _ in $(seq 600); do
      grep -q 'step [0-9]' "$d.log" 2>/dev/null && break
      sleep 0.1
    done
    kill -USR1 "$pid"
    wait "$pid"
    rc=$?
    line=$(grep '^rheocap: stopped by SIGUSR1 at step' "$d.log")
    if ((rc != 4)) || [[ $(grep -c '^rheocap:' "$d.log") != 1 ]] || [[ ! -f $d/checkpoint.h5 ]]; then
      echo "FAIL: SIGUSR1 to mpirun: exit $rc (expected 4), one line and a checkpoint:"
      cat "$d.log"; fail=1
    else
      step=$(sed -n 's/^rheocap: stopped by SIGUSR1 at step \([0-9]*\) .*/\1/p' <<<"$line")
      run 1 sigwhole "$scenes/shear.ini" --set run.steps=$((step + 400)) "${sets[@]}"
      run 3 sigcont "$scenes/shear.ini" --set run.steps=$((step + 400)) "${sets[@]}" \
        --restart "$d/checkpoint.h5"
      compare sigwhole sigcont
      echo "stopped at step $step by SIGUSR1, continued on 3 ranks to $((step + 400))"
    fi ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac
if ((fail)); then echo "mpi_scenes $mode: FAILED"; exit 1; fi
echo "mpi_scenes $mode: passed"
