#!/bin/bash
# The sweep point liquid-1.5-Ar300 / rong / exact / periodic-column as a `fluidbed run`, at a
# fixed coupling interval. Usage: probe.sh FLUIDBED OUTDIR INTERVAL [--set KEY=VALUE ...]
# (interval 0: automatic). Its dt, mu and inlet are property_sweep.cpp's for this point.
set -e
exe=$1; out=$2; iv=$3; shift 3
"$exe" run water-glass --quiet --out "$out" --duration 0.05 --threads 1 \
  --set scene.name=l15 --set material.d=3e-4 --set material.rho_p=1200 \
  --set material.rho_f=800 --set material.mu=5.3151e-4 --set particles.count=300 \
  --set box.width=2.4e-3 --set box.height=1.8e-2 --set box.depth=3e-4 \
  --set box.periodic_x=true --set fluid.nx=1 --set fluid.ny=30 --set fluid.closure=rong \
  --set fluid.voidage_method=exact --set dem.dt=2.25e-6 --set inlet.velocities=2.41e-4 \
  --set run.output_interval=1e-3 --set coupling.interval="$iv" "$@"
