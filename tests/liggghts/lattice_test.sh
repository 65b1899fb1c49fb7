#!/usr/bin/env bash
# lattice_test.sh mpi|solver|rigid|plugin|restart WORK LIGGGHTS PLUGIN COMPARE HERE CASES [-var name value ...]
# mpi:     liggghts-sinter on 1, 2 and 4 MPI ranks give the same final state (and momentum stays zero);
# solver:  fix sinter/implicit on 1, 2 and 4 ranks and as plugin: positions to 1e-10, velocities to
#          1e-5 (the conjugate-gradient tolerance 1e-8 times the iterations' round-off growth), and
#          momentum conserved;
# walls:   as solver, with a wall under the lattice (lattice_wall.in): the wall's contacts enter the solve
#          on every rank alike, and the total momentum is not zero (the wall pulls on the bottom layer);
# rigid:   a drifting and rotating compact keeps its momentum and angular momentum (1 and 2 ranks);
# plugin:  the stock liggghts with the preloaded plugin, on 1 and 2 ranks, gives that state too;
# restart: 50 steps, write_restart, read_restart, 50 steps give the state of 100 straight steps:
#          the positions to 1e-6 R. Not to round-off: at the start of every run LIGGGHTS recomputes the
#          forces from the full-step velocities, while a continuing run used the half-step ones, so any
#          velocity-dependent force (a dashpot) differs by O(dt/2 dv/dt) for that one step.
set -euo pipefail
mode=$1 work=$2 exe=$3 plugin=$4 compare=$5 here=$6 cases=$7
shift 7
mkdir -p "$work" && cd "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
common=(-in "$here/in.lattice" -log none -echo none -screen none -var here "$here" -var cases "$cases"
  -var initial lattice0.restart "$@")
run() { # out ranks command...
  local out=$1 ranks=$2
  shift 2
  if ((ranks == 1)); then stdbuf -oL "$@" "${common[@]}" -var out "$out"; else
    stdbuf -oL mpirun -np "$ranks" "$@" "${common[@]}" -var out "$out"; fi
}
stdbuf -oL "$exe" "${common[@]}" -var stage create
run serial.dump 1 "$exe"
case $mode in
  mpi)
    run two_ranks.dump 2 "$exe"
    run four_ranks.dump 4 "$exe"
    "$compare" serial.dump two_ranks.dump --rtol 1e-10 --momentum
    "$compare" serial.dump four_ranks.dump --rtol 1e-10
    ;;
  solver | walls)
    run two_ranks.dump 2 "$exe"
    run four_ranks.dump 4 "$exe"
    LD_PRELOAD=$plugin run plugin_serial.dump 1 /usr/bin/liggghts
    for other in two_ranks.dump four_ranks.dump plugin_serial.dump; do
      "$compare" serial.dump "$other" --rtol 1e-10 --columns x,y,z
      "$compare" serial.dump "$other" --rtol 1e-5 --columns vx,vy,vz,omegax,omegay,omegaz
    done
    if [[ $mode == solver ]]; then
      "$compare" serial.dump serial.dump --momentum
    elif "$compare" serial.dump serial.dump --momentum; then
      echo "the wall did not act: total momentum is zero"
      exit 1
    fi
    ;;
  rigid)
    run start.dump 1 "$exe" -var nsteps 0
    run two_ranks.dump 2 "$exe"
    "$compare" start.dump serial.dump --conserved
    "$compare" start.dump two_ranks.dump --conserved
    ;;
  plugin)
    LD_PRELOAD=$plugin run plugin_serial.dump 1 /usr/bin/liggghts
    run plugin_two_ranks.dump 2 -x LD_PRELOAD="$plugin" /usr/bin/liggghts
    "$compare" serial.dump plugin_serial.dump --rtol 1e-10
    "$compare" serial.dump plugin_two_ranks.dump --rtol 1e-10
    ;;
  restart)
    stdbuf -oL "$exe" "${common[@]}" -var stage first -var restart lattice.restart
    stdbuf -oL "$exe" "${common[@]}" -var stage second -var restart lattice.restart -var out restarted.dump
    "$compare" serial.dump restarted.dump --atol 2.2e-11 --columns x,y,z
    ;;
  *) echo "unknown mode $mode" >&2; exit 2 ;;
esac
